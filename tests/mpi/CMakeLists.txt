# MPI: `mpirun -n P hmco run` gives the one-process file for P = 1, 2, 3 and any --threads; SIGTERM
# to mpirun mid-study, a rank killed mid-study, and --resume with another P. Only with HMCO_MPI=ON
# (included from the top-level CMakeLists.txt). The tests start mpirun (MPIEXEC_EXECUTABLE) on HMCO_EXE.
hmco_add_gtest(test_mpi
  SOURCES test_mpi_run.cpp
  LIBS hmco_results HDF5::HDF5)
target_compile_definitions(test_mpi PRIVATE HMCO_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_mpi hmco)
