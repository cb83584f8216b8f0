#!/usr/bin/env bash
# Speed of this checkout against an earlier commit, measured in one run on one machine
# (docs/performance.md): builds REV in a folder of its own, runs its benchmarks, then this
# build's `sonar bench all --compare` against them, and checks that both builds give the same
# per-episode results on the same episodes.
#
#   scripts/bench-compare.sh REV [--profile default|mp3d] [--results-shard K/N]
#                                [--agents A,B] [--rounds N] [--out DIR]
#
# --results-shard: check the results on that shard of the split only (the hard split's 220
# episodes take long; the default is every episode). --agents: the agents whose results are
# checked (default sonar). --rounds: old and new are measured in turn this many times (default 2)
# and each figure is the better of its rounds.
#
# A commit from before `sonar bench all` existed is measured with its own `bench render`,
# `bench map`, `bench tpm`, `bench step` and a timed `sonar eval` of the same episodes, and its
# figures are gathered under the keys `bench all` writes.
set -euo pipefail

usage() {
  echo "usage: scripts/bench-compare.sh REV [--profile default|mp3d] [--results-shard K/N]" \
    "[--agents A,B] [--rounds N] [--out DIR]" >&2
  exit 2
}
[ $# -ge 1 ] || usage
rev=$1; shift
profile=default
out=bench-compare
shard=()
agents=sonar
rounds=2
while [ $# -gt 0 ]; do
  case $1 in
    --profile) profile=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --results-shard) shard=(--shard "${2:?}"); shift 2 ;;
    --agents) agents=${2?}; shift 2 ;;  # may be empty: no results check
    --rounds) rounds=${2:?}; shift 2 ;;
    *) usage ;;
  esac
done
case $profile in default) split=val_mini ;; mp3d) split=val_hard_mini ;; *) usage ;; esac

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
new=build/bin/sonar
[ -x "$new" ] || { echo "bench-compare: build this checkout first (make build)" >&2; exit 2; }
sha=$(git rev-parse --verify "$rev^{commit}") || { echo "bench-compare: unknown revision $rev" >&2; exit 2; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
src=$out/src-${sha:0:10}
bld=$out/build-${sha:0:10}
# The old build keeps its source folder: its binary finds the TPM checkpoint there. Remove both
# with `rm -rf DIR && git worktree prune` when done.
if [ ! -x "$bld/bin/sonar" ] || [ ! -d "$src" ]; then
  rm -rf "$src"
  git worktree prune
  git worktree add --detach -f "$src" "$sha" >/dev/null
  cmake -S "$src" -B "$bld" -DCMAKE_BUILD_TYPE=Release -DSONAR_BUILD_TESTS=OFF >/dev/null
  cmake --build "$bld" -j2 --target sonar >/dev/null
fi
old=$bld/bin/sonar

# The evaluation both builds time: shard 1/11 of the mini validation split (bench all's).
"$new" dataset make --split "$split" --out "$out/dataset" >/dev/null
dataset=$out/dataset/$split.json.gz

# One measurement of the old build into $1 (the keys of `bench all`).
measure_old() {
  local to=$1
  if "$old" bench --help | grep -qE "^ +all +"; then
    "$old" bench all --profile "$profile" --out "$to" >/dev/null
    return
  fi
  "$old" bench render --profile "$profile" --out "$out/old-render.json" >/dev/null
  local map_profile=()
  if "$old" bench map --help | grep -q -- --profile; then map_profile=(--profile "$profile"); fi
  "$old" bench map "${map_profile[@]}" --out "$out/old-map.json" >/dev/null
  "$old" bench tpm --out "$out/old-tpm.json" >/dev/null
  "$old" bench step --profile "$profile" --out "$out/old-step.json" >/dev/null
  rm -rf "$out/old-eval"
  local t0 t1
  t0=$(date +%s.%N)
  "$old" eval --dataset "$dataset" --agent sonar --jobs 2 --shard 1/11 --no-progress \
    --out "$out/old-eval" >/dev/null
  t1=$(date +%s.%N)
  python3 - "$out" "$t0" "$t1" "$to" <<'EOF'
import json, sys
out, t0, t1, to = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
load = lambda name: json.load(open(f"{out}/old-{name}.json"))
lines = [json.loads(l) for l in open(f"{out}/old-eval/episodes.jsonl")]
seconds = t1 - t0
run = {"render": load("render"), "map": load("map"), "tpm": load("tpm"), "step": load("step"),
       "eval": {"episodes": len(lines), "steps": sum(l["steps"] for l in lines),
                "seconds": seconds, "episodes_per_hour": 3600 * len(lines) / seconds,
                "steps_per_s": sum(l["steps"] for l in lines) / seconds, "jobs": 2}}
json.dump(run, open(to, "w"), indent=2)
EOF
}

# Old and new take turns, $rounds times, so a machine that drifts in speed drifts for both;
# each figure is the better of its rounds (the most frames/s, the fewest ms or seconds).
for round in $(seq 1 "$rounds"); do
  measure_old "$out/old-$round.json"
  "$new" bench all --profile "$profile" --out "$out/new-$round.json" >/dev/null
done
python3 - "$out" "$rounds" <<'EOF'
import json, sys
out, rounds = sys.argv[1], int(sys.argv[2])
def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)
def best(runs):
    merged = {}
    for section, first in runs[0].items():
        if not isinstance(first, dict):
            merged[section] = first
            continue
        merged[section] = {}
        for key, value in first.items():
            values = [r[section][key] for r in runs if key in r.get(section, {})]
            if not all(number(v) for v in values):
                merged[section][key] = value
            elif key.endswith("_ms") or "_ms_" in key or key == "seconds":
                merged[section][key] = min(values)
            else:
                merged[section][key] = max(values)
    return merged
for who in ("old", "new"):
    runs = [json.load(open(f"{out}/{who}-{r}.json")) for r in range(1, rounds + 1)]
    json.dump(best(runs), open(f"{out}/{who}.json", "w"), indent=2)
old, new = (json.load(open(f"{out}/{w}.json")) for w in ("old", "new"))
print(f"best of {rounds} rounds per build; ratio = new / old")
print(f"{'key':44s} {'old':>12s} {'new':>12s} {'ratio':>8s}")
for section, values in new.items():
    if not isinstance(values, dict) or section not in old:
        continue
    for key, b in values.items():
        a = old[section].get(key)
        if number(a) and number(b):
            ratio = f"{b / a:8.3f}" if a else "       -"
            print(f"{section + '.' + key:44s} {a:12.4g} {b:12.4g} {ratio}")
EOF

# Same results: both builds on the same episodes, compared episode by episode.
status=0
for agent in ${agents//,/ }; do
  for who in old new; do
    bin=$old; [ $who = new ] && bin=$new
    rm -rf "$out/results-$agent-$who"
    "$bin" eval --dataset "$dataset" --agent "$agent" --jobs 2 --no-progress "${shard[@]}" \
      --out "$out/results-$agent-$who" >/dev/null
  done
  a=$out/results-$agent-old/episodes.jsonl b=$out/results-$agent-new/episodes.jsonl
  if cmp -s <(sort "$a") <(sort "$b"); then
    echo "results ($agent): $(wc -l < "$b") episodes of $split ${shard[*]}, every line identical"
  else
    echo "results ($agent): per-episode results differ ($a against $b)"
    status=1
  fi
done
exit $status
