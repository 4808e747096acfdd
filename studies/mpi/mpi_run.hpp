#pragma once
// `hmco run` over the ranks of an MPI job (built when MPI is found, HMCO_MPI; DESIGN.md "Scaling out").
//
// Rank 0 owns the output exactly as one process does (studies/cli/run_steps.hpp: lock, checks,
// journal with checkpoints, --resume, the result file built and published from the journal) and
// deals the runs still to compute out in batches, on request, so a rank that draws short runs asks
// again sooner; it also computes on its own engine thread. Every other rank computes the batches it
// is given with the engine (--threads T each) and sends each finished run back as the run journal's
// own record payload (analysis/results/run_journal.hpp encode_run_record), which rank 0 decodes,
// checks and appends. A run depends only on (config, seed, run index), so the file equals the
// one-process file for any number of ranks and threads.
//
// Stopping: SIGINT/SIGTERM (mpirun passes them to every rank as SIGTERM) or a rank that reports an
// engine error: rank 0 stops dealing, drops runs in flight, writes its progress record, closes the
// journal and prints the resume command (exit 130, or 1 for an error), exactly as one process does.
// A rank that dies makes mpirun stop the others with SIGTERM: the same path; mpirun names the rank.
#include "studies/cli/commands.hpp"

namespace hmco::cli {

// True if an MPI launcher started this process: Open MPI's mpirun (OMPI_COMM_WORLD_SIZE), or a
// PMI / PMIx launcher such as srun or MPICH's mpiexec (PMI_SIZE, PMIX_RANK).
bool launched_by_mpi();

// `hmco run` across MPI_COMM_WORLD: initializes and finalizes MPI; with one rank it is exactly the
// one-process run. Returns this rank's exit code (rank 0's on every rank once rank 0 has decided).
int mpi_run_command(const RunArgs& args);

}  // namespace hmco::cli
