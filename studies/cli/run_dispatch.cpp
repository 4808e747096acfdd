// `hmco run`: one process, or one study over the ranks of an MPI job. Apart from the rest of the
// run steps so that they build into hmco_cli without MPI (the Python module links them too).
#include "studies/cli/commands.hpp"
#include "studies/cli/run_steps.hpp"
#ifdef HMCO_MPI
#include "studies/mpi/mpi_run.hpp"
#endif

namespace hmco::cli {

int run_command(const RunArgs& args) {
#ifdef HMCO_MPI
  // Started by an MPI launcher (mpirun, srun): one study over every rank (studies/mpi/mpi_run.hpp).
  if (launched_by_mpi()) return mpi_run_command(args);
#endif
  return run_one_process(args);
}

}  // namespace hmco::cli
