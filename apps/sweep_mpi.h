// `mpirun -np K lobatto sweep ...`: rank 0 hands out points one at a time to whichever worker
// rank asks, choosing each point's warm-start neighbour then, and gathers the records (it alone
// writes sweep.csv and holds the folder's lock); ranks 1..K-1 solve each point in a fork()ed
// child like the local mode (a crashing solve becomes a "crashed" record, not a dead rank) and
// write the point's files themselves: DIR must be on a filesystem every rank sees.
#pragma once

#include "apps/sweep_plan.h"

namespace lobatto {

// Launched by mpirun/srun: OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK is set. Only then is
// MPI initialised, so the plain command never pays for it.
bool launched_by_mpi();
// Runs the sweep as this rank's part; returns the exit code (rank 0: as the local mode; the
// workers: 0). With one rank it is the local mode with `jobs`; with more, `jobs_given` is
// refused (each worker rank solves one point at a time: start more ranks instead). Throws
// InputError when lobatto was built without MPI.
int run_sweep_mpi(const SweepPlan& plan, int jobs, bool jobs_given);

}  // namespace lobatto
