"""The simulator from Python: its numpy observations are the images `sonar render` writes."""

import math
import subprocess

import numpy as np
import pytest
from PIL import Image

import sonar


def render_cli(binary, scene_path, x, y, yaw_deg, out):
    subprocess.run([binary, "render", "--scene", str(scene_path), "--x", repr(x), "--y", repr(y),
                    "--yaw", repr(yaw_deg), "--out", str(out)], check=True, capture_output=True)
    rgb = np.asarray(Image.open(out / "rgb.png").convert("RGB"))
    depth_mm = np.asarray(Image.open(out / "depth.png")).astype(np.int64)
    semantic = np.asarray(Image.open(out / "semantic.png").convert("RGB"))
    return rgb, depth_mm, semantic


def test_observations_equal_the_cli_render(sonar_binary, val_mini, tmp_path):
    ds = sonar.load_dataset(str(val_mini))
    instances = 0
    for index, yaw_deg in [(0, 0.0), (7, 37.0), (45, -143.0), (90, 101.5)]:
        episode = ds[index]
        scene = ds.scene(index)
        x, y = episode["start_position"]
        out = tmp_path / str(index)
        rgb, depth_mm, semantic = render_cli(sonar_binary, scene.path, x, y, yaw_deg, out)

        sim = sonar.Simulator(scene)
        # The CLI's degrees to radians, in the same operations (core::degToRad).
        yaw = yaw_deg * math.pi / 180.0
        obs = sim.reset((x, y), yaw)
        assert sim.pose == (x, y, yaw)
        assert obs.rgb.shape == (480, 640, 3) and obs.rgb.dtype == np.uint8
        assert obs.depth.shape == (480, 640, 1) and obs.depth.dtype == np.float32
        assert obs.semantic.shape == (480, 640) and obs.semantic.dtype == np.int32
        np.testing.assert_array_equal(obs.rgb, rgb)
        # depth.png holds lround(1000.0f * depth) in millimetres (a float product).
        product = np.float32(1000.0) * obs.depth[:, :, 0]
        assert product.dtype == np.float32
        mm = np.floor(product.astype(np.float64) + 0.5).astype(np.int64)
        np.testing.assert_array_equal(mm, depth_mm)
        # semantic.png colours each instance with one colour: the pixels of one id share it.
        ids = obs.semantic
        for i in np.unique(ids[ids >= 0])[:20]:
            colours = np.unique(semantic[ids == i].reshape(-1, 3), axis=0)
            assert len(colours) == 1, f"instance {i}: {len(colours)} colours"
            instances += 1
    assert instances >= 3


def test_gps_and_compass_are_in_the_episode_start_frame(val_mini):
    # Left turn: compass +30 deg; then a free forward step of 0.25 m goes 30 deg to the left of
    # the start heading: gps = 0.25 (cos 30, sin 30) (x forward, y left).
    ds = sonar.load_dataset(str(val_mini))
    checked = 0
    for i in range(10):
        sim = sonar.Simulator(ds.scene(i), rgb=False)
        obs = sim.reset(ds[i]["start_position"], ds[i]["start_yaw"], ds[i]["object_category"])
        assert obs.gps.tolist() == [0.0, 0.0] and obs.compass == 0.0 and obs.step == 0
        assert obs.rgb.size == 0  # RGB off
        obs = sim.step(sonar.TURN_LEFT)
        assert obs.compass == pytest.approx(math.radians(30.0), abs=1e-12)
        obs = sim.step("MOVE_FORWARD")
        assert sim.steps == 2 and obs.step == 2
        if obs.collided:
            continue
        a = math.radians(30.0)
        assert obs.gps.tolist() == pytest.approx([0.25 * math.cos(a), 0.25 * math.sin(a)],
                                                 abs=1e-9)
        assert sim.path_length == pytest.approx(0.25, abs=1e-9)
        checked += 1
    assert checked >= 5


def test_an_observation_is_a_mapping_of_numpy_arrays(val_mini):
    ds = sonar.load_dataset(str(val_mini))
    sim = sonar.Simulator(ds.scene(3))
    obs = sim.reset(ds[3]["start_position"], 0.5)
    d = dict(obs)
    assert set(d) == {"rgb", "depth", "semantic", "gps", "gps_height", "compass", "collided",
                      "step"}
    assert d["gps_height"] == 0.0
    assert len(obs) == 8 and "depth" in obs and "pose" not in obs
    np.testing.assert_array_equal(d["depth"], obs.depth)
    np.testing.assert_array_equal(obs["semantic"], obs.to_dict()["object_id"])
    assert d["rgb"].shape == (480, 640, 3) and d["gps"].shape == (2,)
    with pytest.raises(KeyError):
        obs["pose"]


def test_a_stale_observation_refuses_to_be_read(val_mini):
    ds = sonar.load_dataset(str(val_mini))
    sim = sonar.Simulator(ds.scene(0), rgb=False)
    first = sim.reset(ds[0]["start_position"], 0.0)
    depth = first.depth
    sim.step(sonar.TURN_RIGHT)
    with pytest.raises(RuntimeError, match="stale"):
        first.depth
    assert depth.shape == (480, 640, 1)  # the copy taken before stays


def test_bad_input_raises_the_cli_message(tmp_path, val_mini):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format_version": 1, "name": 3}')
    with pytest.raises(sonar.InputError, match="bad.json"):
        sonar.Scene.load(str(bad))
    with pytest.raises(sonar.InputError, match="missing.json.gz"):
        sonar.load_dataset(str(tmp_path / "missing.json.gz"))
    ds = sonar.load_dataset(str(val_mini))
    sim = sonar.Simulator(ds.scene(0))
    with pytest.raises(sonar.InputError, match="reset"):
        sim.step(sonar.STOP)
    sim.reset(ds[0]["start_position"], 0.0)
    with pytest.raises(sonar.InputError, match="action"):
        sim.step(7)
    with pytest.raises(sonar.InputError, match="JUMP"):
        sim.step("JUMP")
    with pytest.raises(sonar.InputError, match="giraffe"):
        sim.reset(ds[0]["start_position"], 0.0, "giraffe")
    with pytest.raises(sonar.InputError, match="position"):
        sim.reset((1.0, 2.0, 3.0), 0.0)
    with pytest.raises(IndexError):
        ds[len(ds)]
