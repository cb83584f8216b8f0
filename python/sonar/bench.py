"""``python3 -m sonar.bench``: the agent step timed from Python beside ``sonar bench step``.

    python3 -m sonar.bench --sonar build/bin/sonar --dataset F [--episodes 6] [--max-steps 200]

Runs the loop of ``sonar bench step`` (one render thread; each episode's agent seeded as
``sonar eval`` seeds it) twice in this process: once through ``sonar bench step --dataset F``
(the C++ timing), once from Python, where each ``agent.act(observation)`` is timed with
``time.perf_counter()`` and, inside the binding, without the Python call (``last_act_ms``).
Prints one JSON object with the medians and the overhead ratios.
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
    a = p.parse_args(argv)
    r = subprocess.run([a.sonar, "bench", "step", "--dataset", a.dataset, "--episodes",
                        str(a.episodes), "--max-steps", str(a.max_steps)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr.strip(), file=sys.stderr)
        return r.returncode
    cli = json.loads(r.stdout)
    py_ms, cpp_ms = python_steps(a.dataset, a.episodes, a.max_steps)
    out = {
        "steps": len(py_ms),
        "sonar_bench_step_ms_median": cli["step_ms_median"],
        "python_step_ms_median": statistics.median(py_ms),
        "binding_inner_ms_median": statistics.median(cpp_ms),
        "python_over_bench_step": statistics.median(py_ms) / cli["step_ms_median"],
        "python_over_inner_total": sum(py_ms) / sum(cpp_ms),
    }
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
