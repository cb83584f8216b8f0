#!/usr/bin/env bash
# make check-sanitize (docs/hardening.md): the unit suite under AddressSanitizer +
# UndefinedBehaviorSanitizer (leaks included), then the multi-threaded tests under
# ThreadSanitizer. Any report fails the run (halt_on_error); suppressions name only
# third-party libraries (scripts/sanitizers/*.supp).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizers/common.sh
TSAN_DIR="${TSAN_DIR:-build-tsan}"

# Left out of the ASan run, each for its time under it (GCC Release in brackets) and because
# tests that do run take the same code through ASan:
#   PerceptionCli.HttpPerceptionGivesTheSameEpisodesAsInProcess  380 s [46]: two evaluations
#       over HTTP; HttpTransport.*, HttpClients.* and the other PerceptionCli tests run the
#       client, the server and the protocol
#   Cli.ShardsMergeIntoWhatTheSingleRunWrites                    154 s [50]: four evaluations;
#       Cli.SlurmArrayScript... runs shards and their merge, Runner.* the runner
#   Cli.MpiRanksGiveWhatOneWorkerGives                           147 s [53]: mpirun; Open MPI
#       is not instrumented and keeps its allocations to exit by design
#   PerceptionCli.KillingTheServerMidRunLosesNoEpisodeAndARestartIsUsedAgain  121 s [13]: an
#       evaluation over HTTP with a server killed and restarted; the TSan run has it
#   TargetPrediction.SmokeTrainingLowersTheLoss                  113 s [30]: libtorch training
#       steps (libtorch is not instrumented); Cli.TpmMakeDataTrainEvaluateSmoke trains too
#   Cli.AblateWritesTheTableWithIntervalsAndPairedDifferences     48 s [24]: eleven agent rows
#       through the runner and the paired comparison that Comparison.* runs
ASAN_SKIP='^(PerceptionCli\.HttpPerceptionGivesTheSameEpisodesAsInProcess|Cli\.ShardsMergeIntoWhatTheSingleRunWrites|Cli\.MpiRanksGiveWhatOneWorkerGives|PerceptionCli\.KillingTheServerMidRunLosesNoEpisodeAndARestartIsUsedAgain|TargetPrediction\.SmokeTrainingLowersTheLoss|Cli\.AblateWritesTheTableWithIntervalsAndPairedDifferences)$'

configure_asan
cmake --build "$ASAN_DIR" -j"$JOBS"
(
  cd "$ASAN_DIR"
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=0"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
  ctest -j"$JOBS" --output-on-failure -E "$ASAN_SKIP"
)

# ThreadSanitizer: the runner's worker threads (--jobs 2, resume after a kill), the renderer's
# row threads and the HTTP perception server. Cli.ShardsMerge... runs the same runner with
# --jobs 2 four times over (277 s under TSan) and is left to the ASan run.
TSAN_TESTS='^(Runner\..*|Cli\.EvalKilledMidwayThenResumedGivesTheSameSummary|Cli\.BenchRenderReportsFramesPerSecond|PerceptionCli\.KillingTheServerMidRunLosesNoEpisodeAndARestartIsUsedAgain)$'
cmake -S . -B "$TSAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" -DSONAR_SANITIZE=thread >/dev/null
cmake --build "$TSAN_DIR" -j"$JOBS" --target sonar eval_test cli_test perception_test
(
  cd "$TSAN_DIR"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SUPP/tsan.supp"
  ctest -j"$JOBS" --output-on-failure -R "$TSAN_TESTS"
)
echo "check-sanitize: no sanitizer report"
