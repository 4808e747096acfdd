# With MPI (HMCO_MPI AUTO and found, or ON): `hmco run` under mpirun / srun runs one study over every rank (mpi_run.hpp).
target_sources(hmco PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mpi_run.cpp)
target_link_libraries(hmco PRIVATE MPI::MPI_CXX)
target_compile_definitions(hmco PRIVATE HMCO_MPI=1)
