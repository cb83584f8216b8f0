#pragma once

#include <optional>

#include "sonar/eval/dataset.hpp"
#include "sonar/eval/runner.hpp"

namespace sonar::apps {

/// Whether this build has MPI (`sonar eval --mpi`).
bool mpiAvailable();

/// Runs the evaluation, on MPI ranks when `mpi` (docs/cluster.md): rank 0 keeps the output
/// folder (run.json, --resume, episodes.jsonl in single-run order, summaries) and hands out
/// blocks of `block` episodes to the other ranks as they ask, while its own `jobs` threads take
/// episodes from the same queue. Returns the outcome on rank 0 (or without MPI) and nullopt on
/// the other ranks, which write nothing. An error on one rank aborts the job (exit 2). Without
/// MPI in the build, `mpi` throws core::InputError naming --mpi.
std::optional<eval::RunOutcome> runDistributed(const eval::EpisodeDataset& dataset,
                                               const eval::AgentFactory& factory,
                                               eval::RunnerConfig config, bool mpi, int block);

}  // namespace sonar::apps
