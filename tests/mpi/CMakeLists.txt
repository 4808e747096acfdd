# MPI: `mpirun -n P hmco run` gives the one-process file for P = 1, 2, 3 and any --threads; SIGTERM
# to mpirun mid-study, a rank killed mid-study, and --resume with another P. Only in a build with MPI
# (included from the top-level CMakeLists.txt). The tests start mpirun (MPIEXEC_EXECUTABLE) on this
# build's hmco, each up to 3 ranks on the machine's cores: one at a time (RESOURCE_LOCK).
hmco_add_gtest(test_mpi
  SOURCES test_mpi_run.cpp
  LIBS hmco_results HDF5::HDF5
  LABELS mpi processes
  PROPERTIES RESOURCE_LOCK mpi COST 100)  # COST: scheduled first on a cold tree, beside the rest
target_compile_definitions(test_mpi PRIVATE HMCO_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_mpi hmco hmco_reach)  # hmco_reach: the plugin case
