# Reliability: interrupt / kill / resume of `hmco run`, concurrent writers and readers of one output,
# injected and real disk-full faults, damaged journals, unusable output paths, commands aimed at
# files that belong to something else, hostile files and configs. The tests spawn the hmco program
# (HMCO_EXE), so it must be built first. Progress of a running study is read from its journal with
# results::scan_journal (hence hmco_results).
hmco_add_gtest(test_reliability
  SOURCES test_interrupt_resume.cpp test_concurrent_access.cpp test_faults.cpp test_journal_recovery.cpp
          test_output_paths.cpp test_output_ownership.cpp test_hostile_inputs.cpp test_input_bombs.cpp
  LIBS hmco_results HDF5::HDF5
  LABELS processes)
add_dependencies(test_reliability hmco)
# Precision studies ([study.precision]) run by the program: same runs as a fixed study, the rule's
# cell outcome, resume from any journal prefix, SIGKILL + resume, key checks, shards + merge.
hmco_add_gtest(test_precision SOURCES test_precision.cpp LIBS hmco_cli HDF5::HDF5 LABELS processes)
add_dependencies(test_precision hmco)
