"""Agents driven from Python: the same per-episode results as `sonar eval`."""

import json
import subprocess
import sys
import time

import numpy as np
import pytest

import sonar
import sonar.habitat


def play(ds, index, agent, simulator):
    """Plays episode `index` as `sonar eval` does, the actions chosen in Python; returns the
    results line and the (Python, C++) act times [ms]."""
    session = ds.start(index, simulator)
    agent.reset(session.goal, session.agent_seed)
    py_ms, cpp_ms = [], []
    while not session.done:
        obs = session.observation
        t0 = time.perf_counter()
        action = agent.act(obs)
        py_ms.append(1000.0 * (time.perf_counter() - t0))
        cpp_ms.append(agent.last_act_ms)
        session.step(action)
    return session.result_line(agent), py_ms, cpp_ms


def test_a_python_loop_gives_the_results_of_sonar_eval(val_mini, cli_run):
    ds = sonar.load_dataset(str(val_mini))
    agent = sonar.make_agent("sonar")
    sim = sonar.Simulator(rgb=agent.uses_rgb)
    py_total = cpp_total = 0.0
    for i in range(20):
        line, py_ms, cpp_ms = play(ds, i, agent, sim)
        assert line == cli_run[ds[i]["episode_id"]], f"episode {i}"
        py_total += sum(py_ms)
        cpp_total += sum(cpp_ms)
    # The Python call around act() costs under 10 % of the step (the same steps, the same run).
    assert py_total <= 1.10 * cpp_total, (py_total, cpp_total)


def test_python_m_sonar_eval_writes_the_episodes_of_sonar_eval(val_mini, cli_run, tmp_path):
    out = tmp_path / "py_eval"
    r = subprocess.run([sys.executable, "-m", "sonar.eval", "--dataset", str(val_mini),
                        "--agent", "sonar", "--episodes", "20", "--jobs", "2", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "sonar: 20 episodes" in r.stdout
    lines = (out / "episodes.jsonl").read_text().splitlines()
    assert sorted(lines) == sorted(cli_run.values())
    summary = json.loads((out / "summary.json").read_text())
    assert summary["episodes"] == 20


def to_habitat(obs, scene_labels, normalise):
    """Our observation in habitat-lab's ObjectNav conventions (sonar/habitat.py's docstring)."""
    d = obs.to_dict()
    depth = d["depth"]
    if normalise:
        depth = ((depth - np.float32(0.5)) / np.float32(4.5)).astype(np.float32)
    hab = {
        "depth": depth,
        # habitat: [forward, right] of the start frame; ours is (forward, left).
        "gps": np.array([d["gps"][0], -d["gps"][1]]),
        "compass": np.array([d["compass"]]),
        "semantic": d["object_id"][:, :, None],
        # Not a habitat sensor: the simulated VLM's room-type ground truth, passed through.
        "room_type": d["room_type"],
        "room_id": d["room_id"],
    }
    if "rgb" in d:
        hab["rgb"] = d["rgb"]
    return hab


def test_the_habitat_adapter_reproduces_sonar_eval(val_mini, cli_run):
    ds = sonar.load_dataset(str(val_mini))
    sim = sonar.Simulator(rgb=False)
    for i in range(4):
        scene_objects = json.load(open(ds[i]["scene_path"]))["objects"]
        categories = {o["id"]: o["category"] for o in scene_objects}
        adapter = sonar.habitat.SonarAgent("sonar", depth="metres",
                                           semantic_categories=categories)
        session = ds.start(i, sim)
        adapter.reset(seed=session.agent_seed)
        goal = np.array([sonar.habitat.MP3D_CATEGORIES[session.category]], dtype=np.int64)
        while not session.done:
            obs = to_habitat(session.observation, categories, normalise=False)
            obs["objectgoal"] = goal
            action = adapter.act(obs)
            assert set(action) == {"action"}
            session.step(action["action"])
        assert session.result_line(adapter.agent) == cli_run[ds[i]["episode_id"]], f"episode {i}"


def test_normalised_depth_comes_back_in_metres(val_mini):
    ds = sonar.load_dataset(str(val_mini))
    sim = sonar.Simulator(ds.scene(0), rgb=False)
    obs = sim.reset(ds[0]["start_position"], 0.0)
    hab = to_habitat(obs, {}, normalise=True)
    assert hab["depth"].min() >= 0.0 and hab["depth"].max() <= 1.0
    adapter = sonar.habitat.SonarAgent("frontier")
    hab["objectgoal"] = np.array([3])
    metres = adapter.observation(hab)["depth"]
    np.testing.assert_allclose(metres, obs.depth[:, :, 0], rtol=0, atol=2e-6)


def test_a_3d_gps_gives_the_height_the_agent_tracks_floors_with(val_mini):
    ds = sonar.load_dataset(str(val_mini))
    sim = sonar.Simulator(ds.scene(0), rgb=False)
    hab = to_habitat(sim.reset(ds[0]["start_position"], 0.0), {}, normalise=True)
    hab["objectgoal"] = np.array([3])
    adapter = sonar.habitat.SonarAgent("frontier")
    assert "gps_height" not in adapter.observation(hab)
    # habitat's dimensionality 3: [x, y, z] of the start frame, +x right, +y up, -z forward.
    hab["gps"] = np.array([0.5, 2.9, -1.5], np.float32)
    out = adapter.observation(hab)
    assert out["gps"].tolist() == [1.5, -0.5]
    assert out["gps_height"] == pytest.approx(2.9)
    with pytest.raises(sonar.InputError, match="2 or 3 numbers"):
        adapter.observation(dict(hab, gps=np.zeros(4)))


def test_hm3d_category_ids_map_to_our_categories():
    adapter = sonar.habitat.SonarAgent("random", categories=sonar.habitat.HM3D_CATEGORIES)
    assert adapter._category_of_id[3] == "toilet"
    with pytest.raises(sonar.InputError, match="giraffe"):
        sonar.habitat.SonarAgent("random", categories={"giraffe": 0})


def test_bad_observations_and_names_raise_clear_errors(val_mini):
    agent = sonar.make_agent("frontier")
    with pytest.raises(sonar.InputError, match="reset"):
        agent.act({})
    with pytest.raises(sonar.InputError, match="giraffe"):
        agent.reset("giraffe")
    with pytest.raises(sonar.InputError, match="0..20"):
        agent.reset(21)
    agent.reset("toilet", 1)
    good = {"depth": np.full((480, 640, 1), 2.0, np.float32), "gps": np.zeros(2),
            "compass": np.zeros(1)}
    assert agent.act(good) in (0, 1, 2, 3)
    with pytest.raises(sonar.InputError, match=r"depth.*shape"):
        agent.act(dict(good, depth=np.zeros((480, 640, 3), np.float32)))
    with pytest.raises(sonar.InputError, match=r"depth.*dtype"):
        agent.act(dict(good, depth=np.zeros((480, 640), np.uint8)))
    with pytest.raises(sonar.InputError, match=r"rgb.*480 x 640"):
        agent.act(dict(good, rgb=np.zeros((240, 320, 3), np.uint8)))
    with pytest.raises(sonar.InputError, match=r"camera's 480 x 640 pixels, got 240 x 320"):
        agent.act(dict(good, depth=np.full((240, 320), 2.0, np.float32)))
    with pytest.raises(sonar.InputError, match="gps"):
        agent.act(dict(good, gps=np.zeros(3)))
    with pytest.raises(sonar.InputError, match="compass"):
        agent.act({"depth": good["depth"], "gps": good["gps"]})
    with pytest.raises(sonar.InputError, match="--agent"):
        sonar.make_agent("giraffe")
    with pytest.raises(sonar.InputError, match="--disable"):
        sonar.make_agent("sonar", disable=["XYZ"])
    with pytest.raises(sonar.InputError, match="oracle"):
        sonar.make_agent("oracle")
    adapter = sonar.habitat.SonarAgent("frontier")
    adapter.reset()
    with pytest.raises(sonar.InputError, match="objectgoal"):
        adapter.act({"objectgoal": np.array([99]), "depth": good["depth"], "gps": good["gps"],
                     "compass": good["compass"]})


def test_the_maps_are_numpy_layers_of_one_grid(val_mini):
    ds = sonar.load_dataset(str(val_mini))
    agent = sonar.make_agent("sonar")
    sim = sonar.Simulator(rgb=False)
    session = ds.start(0, sim)
    agent.reset(session.goal, session.agent_seed)
    for _ in range(40):
        session.step(agent.act(session.observation))
    maps = agent.maps()
    shape = maps["obstacle"].shape
    for key in ("explored", "frontier", "target_semantic", "target_confidence", "multi_label",
                "multi_confidence", "value", "value_confidence", "tpm_distance"):
        assert maps[key].shape == shape, key
    assert maps["explored"].dtype == np.uint8 and maps["explored"].sum() > 100
    assert maps["obstacle"].sum() > 0
    assert maps["resolution"] > 0
    assert maps["tpm_points"].ndim == 2 and maps["tpm_points"].shape[1] == 2
    if len(maps["tpm_points"]):
        assert np.isfinite(maps["tpm_distance"]).all()
        assert maps["tpm_distance"].min() < maps["resolution"]
    info = agent.episode_info()
    assert "phase_steps" in info
    with pytest.raises(sonar.InputError, match="random"):
        sonar.make_agent("random").maps()
