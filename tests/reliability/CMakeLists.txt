# Reliability: interrupt / kill / resume of `hmco run`, I/O and numerical faults, hostile files and
# configs. The tests spawn the hmco program (HMCO_EXE), so it must be built first.
hmco_add_gtest(test_reliability
  SOURCES test_interrupt_resume.cpp test_faults.cpp
  LIBS hmco_results HDF5::HDF5)
add_dependencies(test_reliability hmco)
