"""``python3 -m sonar.eval``: ``sonar eval`` from Python, the same flags and the same files.

    python3 -m sonar.eval --dataset F --agent A [--episodes N] --out DIR
"""

import argparse
import sys

import sonar


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m sonar.eval",
                                description="Run an agent on episodes (as sonar eval)")
    p.add_argument("--dataset", required=True, help="Episodes (.json.gz)")
    p.add_argument("--agent", default="sonar", help="sonar, frontier, fbe, oracle or random")
    p.add_argument("--out", required=True, help="Output folder")
    p.add_argument("--episodes", type=int, default=0, help="Only the first N episodes")
    p.add_argument("--jobs", type=int, default=1, help="Worker threads")
    p.add_argument("--shard", default=None, help="Run only shard K of N (K/N)")
    p.add_argument("--seed", type=int, default=0, help="Run seed")
    p.add_argument("--max-steps", type=int, default=500, help="Step limit")
    p.add_argument("--disable", default="", help="Comma list of SONAR components (STL,MOL,TPM,VM)")
    p.add_argument("--config", default=None, help="YAML overrides of the agent config")
    p.add_argument("--detector", default=None, help="Simulated detector preset")
    p.add_argument("--tpm", default=None, help="TPM checkpoint")
    p.add_argument("--perception", default=None, help="Detector and VLM services at this URL")
    p.add_argument("--perception-config", default=None, help="YAML perception settings")
    p.add_argument("--resume", action="store_true", help="Keep finished episodes in --out")
    a = p.parse_args(argv)
    try:
        s = sonar.evaluate(a.dataset, agent=a.agent, out=a.out, episodes=a.episodes, jobs=a.jobs,
                           shard=a.shard, seed=a.seed, max_steps=a.max_steps,
                           disable=[d for d in a.disable.split(",") if d], config=a.config,
                           detector=a.detector, tpm=a.tpm, resume=a.resume,
                           perception=a.perception, perception_config=a.perception_config)
    except sonar.InputError as e:
        print(f"sonar: {e}", file=sys.stderr)
        return 2
    print(f"{a.agent}: {s['episodes']} episodes, SR {s['success']}, SPL {s['spl']}, "
          f"SoftSPL {s['soft_spl']}, DTS {s['dts']} m; wrote "
          f"{a.out}/{{episodes.jsonl,summary.json,summary.md,summary.html}}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
