"""``python3 -m sonar.bench``: the agent step timed from Python beside ``sonar bench step``.

    python3 -m sonar.bench --sonar build/bin/sonar --dataset F [--episodes 6] [--max-steps 200]

Runs the loop of ``sonar bench step`` (one render thread; each episode's agent seeded as
``sonar eval`` seeds it) both ways, in turns, ``--rounds`` times: through ``sonar bench step
--dataset F`` (the C++ timing), and from Python, where each ``agent.act(observation)`` is timed
with ``time.perf_counter()`` and, inside the binding, without the Python call
(``last_act_ms``). Prints one JSON object with each way's best median and the ratios; the last
ratio, Python's time over the binding's inner time on the same steps, does not depend on how
fast the machine is at the moment.
"""

import argparse
import json
import statistics
import subprocess
import sys
import time

import sonar


def python_steps(dataset, episodes, max_steps):
    ds = sonar.load_dataset(dataset)
    agent = sonar.make_agent("sonar")
    py_ms, cpp_ms = [], []
    sims = {}
    for i in range(min(episodes, len(ds))):
        e = ds[i]
        if e["scene_path"] not in sims:
            sims[e["scene_path"]] = sonar.Simulator(ds.scene(i), rgb=agent.uses_rgb, threads=1)
        sim = sims[e["scene_path"]]
        obs = sim.reset(e["start_position"], e["start_yaw"], e["object_category"])
        agent.reset(e["object_category"], sonar.episode_seed(0, e["episode_id"]))
        for _ in range(max_steps):
            t0 = time.perf_counter()
            action = agent.act(obs)
            py_ms.append(1000.0 * (time.perf_counter() - t0))
            cpp_ms.append(agent.last_act_ms)
            if action == sonar.STOP:
                break
            obs = sim.step(action)
    return py_ms, cpp_ms


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m sonar.bench", description=__doc__.split("\n")[0])
    p.add_argument("--sonar", required=True, help="The sonar binary (for sonar bench step)")
    p.add_argument("--dataset", required=True, help="Episodes (.json.gz)")
    p.add_argument("--episodes", type=int, default=6)
    p.add_argument("--max-steps", type=int, default=200)
    p.add_argument("--rounds", type=int, default=2)
    a = p.parse_args(argv)
    cli_medians, py_medians, inner_medians, py_total, inner_total = [], [], [], 0.0, 0.0
    for _ in range(max(1, a.rounds)):
        r = subprocess.run([a.sonar, "bench", "step", "--dataset", a.dataset, "--episodes",
                            str(a.episodes), "--max-steps", str(a.max_steps)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stderr.strip(), file=sys.stderr)
            return r.returncode
        cli_medians.append(json.loads(r.stdout)["step_ms_median"])
        py_ms, cpp_ms = python_steps(a.dataset, a.episodes, a.max_steps)
        py_medians.append(statistics.median(py_ms))
        inner_medians.append(statistics.median(cpp_ms))
        py_total += sum(py_ms)
        inner_total += sum(cpp_ms)
    out = {
        "steps_per_round": len(py_ms),
        "rounds": max(1, a.rounds),
        "sonar_bench_step_ms_median": min(cli_medians),
        "python_step_ms_median": min(py_medians),
        "binding_inner_ms_median": min(inner_medians),
        "python_over_bench_step": min(py_medians) / min(cli_medians),
        "python_over_inner_total": py_total / inner_total,
        "per_round": {"sonar_bench_step": cli_medians, "python": py_medians,
                      "inner": inner_medians},
    }
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
