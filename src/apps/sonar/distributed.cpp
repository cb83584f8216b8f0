#include "apps/sonar/distributed.hpp"

#include <chrono>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sonar/core/error.hpp"

#ifdef SONAR_WITH_MPI
#include <mpi.h>
#endif

namespace sonar::apps {

#ifndef SONAR_WITH_MPI

bool mpiAvailable() { return false; }

std::optional<eval::RunOutcome> runDistributed(const eval::EpisodeDataset& dataset,
                                               const eval::AgentFactory& factory,
                                               eval::RunnerConfig config, bool mpi, int /*block*/) {
  if (mpi) {
    throw core::InputError("--mpi", "",
                           "this sonar was built without MPI (install libopenmpi-dev and "
                           "openmpi-bin, then rebuild; docs/cluster.md)");
  }
  return eval::runEvaluation(dataset, factory, config);
}

#else

bool mpiAvailable() { return true; }

namespace {

enum Tag : int { kRequest = 1, kBlock = 2, kResult = 3 };

/// Message tags of one evaluation: every rank runs the same evaluations in the same order
/// (ablate's rows), so a rank already asking for the next row's episodes is not answered from
/// this row's queue.
struct Tags {
  int request, block, result;
  explicit Tags(int round)
      : request(kRequest + 4 * round), block(kBlock + 4 * round), result(kResult + 4 * round) {}
};

/// MPI_Init on first use, MPI_Finalize at exit (after every rank finished its work).
struct MpiSession {
  int rank = 0, size = 1;
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() { MPI_Finalize(); }
  static MpiSession& get() {
    static MpiSession session;
    return session;
  }
};

/// Rank 0's side: answers block requests and takes results until every other rank is done.
/// Polls (with a short sleep) rather than blocking in MPI_Recv, whose busy wait would take a
/// core from rank 0's own workers.
class Dispatcher : public eval::RemoteWorkers {
 public:
  Dispatcher(int ranks, int block, Tags tags) : ranks_(ranks), block_(block), tags_(tags) {}
  void serve(const std::function<std::vector<std::size_t>(std::size_t)>& take,
             const std::function<void(const std::string&)>& finished) override {
    int active = ranks_ - 1;
    while (active > 0) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, tags_.request, MPI_COMM_WORLD, &flag, &status);
      if (!flag) MPI_Iprobe(MPI_ANY_SOURCE, tags_.result, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      if (status.MPI_TAG == tags_.request) {
        MPI_Recv(nullptr, 0, MPI_BYTE, status.MPI_SOURCE, tags_.request, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        std::vector<std::uint64_t> block;
        for (std::size_t i : take(static_cast<std::size_t>(block_))) block.push_back(i);
        MPI_Send(block.data(), static_cast<int>(block.size()), MPI_UINT64_T, status.MPI_SOURCE,
                 tags_.block, MPI_COMM_WORLD);
        if (block.empty()) --active;  // that rank is done
      } else {
        int n = 0;
        MPI_Get_count(&status, MPI_CHAR, &n);
        std::string line(static_cast<std::size_t>(n), '\0');
        MPI_Recv(line.data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        finished(line);
      }
    }
  }

 private:
  int ranks_, block_;
  Tags tags_;
};

}  // namespace

std::optional<eval::RunOutcome> runDistributed(const eval::EpisodeDataset& dataset,
                                               const eval::AgentFactory& factory,
                                               eval::RunnerConfig config, bool mpi, int block) {
  if (!mpi) return eval::runEvaluation(dataset, factory, config);
  if (block < 1) throw core::InputError("--mpi-block", "", "expected a positive integer");
  MpiSession& session = MpiSession::get();
  static int round = 0;
  const Tags tags(round++);
  try {
    if (session.rank == 0) {
      Dispatcher dispatcher(session.size, block, tags);
      if (session.size > 1) config.remote = &dispatcher;
      config.canonical_order = true;
      return eval::runEvaluation(dataset, factory, config);
    }
    config.jobs = 1;  // one episode at a time per rank: run one rank per core
    double mpi_seconds = 0.0;
    int episodes = 0;
    auto timed = [&](auto&& f) {
      const auto t0 = std::chrono::steady_clock::now();
      f();
      mpi_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    eval::runRemoteWorker(
        dataset, factory, config,
        [&] {
          std::vector<std::uint64_t> block_ids;
          timed([&] {
            MPI_Send(nullptr, 0, MPI_BYTE, 0, tags.request, MPI_COMM_WORLD);
            MPI_Status status;
            MPI_Probe(0, tags.block, MPI_COMM_WORLD, &status);
            int n = 0;
            MPI_Get_count(&status, MPI_UINT64_T, &n);
            block_ids.resize(static_cast<std::size_t>(n));
            MPI_Recv(block_ids.data(), n, MPI_UINT64_T, 0, tags.block, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
          });
          return std::vector<std::size_t>(block_ids.begin(), block_ids.end());
        },
        [&](const std::string& line) {
          ++episodes;
          timed([&] {
            MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, tags.result,
                     MPI_COMM_WORLD);
          });
        });
    // One write: mpirun joins the ranks' streams, and piece by piece they interleave.
    std::ostringstream said;
    said << "mpi rank " << session.rank << ": " << episodes << " episodes, "
         << (episodes > 0 ? 1000.0 * mpi_seconds / episodes : 0.0)
         << " ms per episode in MPI calls\n";
    std::cerr << said.str() << std::flush;
    return std::nullopt;
  } catch (const std::exception& e) {
    if (session.size > 1) {
      // The other ranks would wait for this one for ever: end the job.
      std::cerr << "sonar: rank " << session.rank << ": " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    throw;
  }
}

#endif

}  // namespace sonar::apps
