#!/usr/bin/env bash
# One Slurm array task per shard of a `sonar eval` run, then a merge job (docs/cluster.md).
#
#   sbatch --array=1-16 scripts/slurm/eval_array.sbatch DATASET AGENT OUT [extra eval flags]
#
# Task K runs `sonar eval ... --shard K/N --resume --out OUT/shard_K` (N = the array's size), so
# a task that is requeued or rerun continues where it stopped. The last task to be submitted also
# submits the merge job, which runs once every array task has ended successfully:
#   sonar merge OUT/shard_1 ... OUT/shard_N --out OUT/merged
# Environment: SONAR (the binary, default build/bin/sonar), SONAR_JOBS (threads per task,
# default the task's CPUs).
#SBATCH --job-name=sonar-eval
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=sonar-eval-%A_%a.log
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=1-N $0 DATASET AGENT OUT [extra sonar eval flags]" >&2
  exit 2
fi
dataset=$1 agent=$2 out=$3
shift 3
sonar=${SONAR:-build/bin/sonar}
: "${SLURM_ARRAY_TASK_ID:?run with sbatch --array=1-N}"
k=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:?}
jobs=${SONAR_JOBS:-${SLURM_CPUS_PER_TASK:-1}}

mkdir -p "$out"
if [ "$k" -eq "$n" ]; then
  # The merge waits for the whole array (afterok: every task succeeded).
  shards=()
  for i in $(seq 1 "$n"); do shards+=("$out/shard_$i"); done
  sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=sonar-merge \
    --output="$out/merge-%j.log" --wrap="$sonar merge ${shards[*]} --out $out/merged"
fi
"$sonar" eval --dataset "$dataset" --agent "$agent" --shard "$k/$n" --jobs "$jobs" \
  --resume --no-progress --out "$out/shard_$k" "$@"
