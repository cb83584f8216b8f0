#!/usr/bin/env bash
# make check-sanitize (docs/hardening.md): the unit suite under AddressSanitizer +
# UndefinedBehaviorSanitizer (leaks included), then the multi-threaded tests under
# ThreadSanitizer. Any report fails the run (halt_on_error); suppressions name only
# third-party libraries (scripts/sanitizers/*.supp).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizers/common.sh
TSAN_DIR="${TSAN_DIR:-build-tsan}"

# Too slow under ASan for the CI budget (each runs the same code as tests that do run):
#   PerceptionCli.HttpPerceptionGivesTheSameEpisodesAsInProcess  two full evaluations over HTTP
#   TargetPrediction.SmokeTrainingLowersTheLoss                   libtorch training steps
#   Cli.AblateWritesTheTableWithIntervalsAndPairedDifferences     eleven agent rows
#   Cli.MpiRanksGiveWhatOneWorkerGives                            mpirun (Open MPI is not
#                                                                 instrumented and leaks by design)
#   Cli.SlurmArrayScriptRunsItsShardAndSubmitsTheMerge            three evaluations of a shard
ASAN_SKIP='^(PerceptionCli\.HttpPerceptionGivesTheSameEpisodesAsInProcess|TargetPrediction\.SmokeTrainingLowersTheLoss|Cli\.AblateWritesTheTableWithIntervalsAndPairedDifferences|Cli\.MpiRanksGiveWhatOneWorkerGives|Cli\.SlurmArrayScriptRunsItsShardAndSubmitsTheMerge)$'

configure_asan
cmake --build "$ASAN_DIR" -j"$JOBS"
(
  cd "$ASAN_DIR"
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=0"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
  ctest -j"$JOBS" --output-on-failure -E "$ASAN_SKIP"
)

# ThreadSanitizer: the runner's worker threads, resume and shards, the HTTP perception server.
TSAN_TESTS='^(Runner\..*|Cli\.EvalKilledMidwayThenResumedGivesTheSameSummary|Cli\.ShardsMergeIntoWhatTheSingleRunWrites|Cli\.BenchRenderReportsFramesPerSecond|PerceptionCli\.KillingTheServerMidRunLosesNoEpisodeAndARestartIsUsedAgain)$'
cmake -S . -B "$TSAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSONAR_SANITIZE=thread >/dev/null
cmake --build "$TSAN_DIR" -j"$JOBS" --target sonar eval_test cli_test perception_test
(
  cd "$TSAN_DIR"
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SUPP/tsan.supp"
  ctest -j"$JOBS" --output-on-failure -R "$TSAN_TESTS"
)
echo "check-sanitize: no sanitizer report"
