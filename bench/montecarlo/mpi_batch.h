#pragma once

#include <iosfwd>
#include <optional>
#include <vector>

#include "bench/montecarlo/batch.h"

/// Monte Carlo batches over MPI ranks (`mpirun -np N deltabench batch ...`).
///
/// Every rank parses the same command line and loads the same scenario. Rank 0 checks the
/// output directory, hands out episode indices one at a time to whichever rank is free
/// (dynamic load balancing: episodes that fail early are short), appends the rows the
/// ranks send back to episodes.csv as they arrive and writes every output file, so they
/// are byte-identical to a single-process run with the same seed. Rank 0 also runs
/// episodes itself, on a second thread (MPI calls stay on its main thread); the other
/// ranks run one episode at a time in their own process, no forking. Waiting ranks poll
/// with short sleeps instead of spinning, so oversubscribed ranks do not steal cores.
///
/// A rank that dies makes mpirun end the job; rank 0 then prints, on SIGTERM, the episodes
/// every rank held, and keeps in DIR/mpi_in_flight.txt (rewritten at most once a second,
/// removed when the batch completes) the episodes handed out and not yet returned. `--resume` finishes the batch.
///
/// The component is optional: without MPI at build time (DELTABENCH_HAVE_MPI undefined)
/// a launch under mpirun with more than one rank is refused with a clear error.
namespace deltabench::bench {

/// True when this process was started by an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE
/// or PMIX_SIZE in the environment, the variables MpiLaunchRanks reads).
bool LaunchedByMpi();

/// The number of ranks the MPI launcher started (from the environment; 1 when none).
int MpiLaunchRanks();

/// This process's rank as the MPI launcher set it (OMPI_COMM_WORLD_RANK, PMI_RANK or
/// PMIX_RANK; 0 when none): rank 0 is the one that writes the outputs.
int MpiLaunchRank();

/// True when this build has the MPI component.
bool HaveMpi();

struct MpiRankTime {
  int rank{0};
  std::int64_t episodes{0};
  double busy_s{0.0};  ///< wall time spent running episodes
};

struct MpiBatchResult {
  BatchReport report;               ///< rank 0 only
  std::vector<MpiRankTime> ranks;   ///< rank 0 only, by rank
  bool root{false};                 ///< true on rank 0
};

/// Per-rank episodes and busy time, and the spread of the busy times ((max - min) / max),
/// one line each (what `batch --verbose` prints on stderr under mpirun).
void PrintRankTimes(const std::vector<MpiRankTime>& ranks, std::ostream& err);

/// Runs the batch over the MPI ranks (MPI_Init .. MPI_Finalize inside). Throws what
/// RunBatches throws on rank 0 (the other ranks are told to stop first); throws InputError
/// without the MPI component when more than one rank was launched.
MpiBatchResult RunBatchesMpi(std::vector<BatchCell>& cells, const BatchOptions& options);

}  // namespace deltabench::bench
