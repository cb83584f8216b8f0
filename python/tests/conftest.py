"""Fixtures shared by the Python tests: the CLI binary and a val_mini dataset made by it."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def sonar_binary():
    path = os.environ.get("SONAR_BINARY", str(ROOT / "build" / "bin" / "sonar"))
    assert os.access(path, os.X_OK), f"no sonar binary at {path} (build first)"
    return path


@pytest.fixture(scope="session")
def val_mini(sonar_binary, tmp_path_factory):
    """The val_mini split (220 episodes, houses 1001-1011), as `sonar dataset make` writes it."""
    out = tmp_path_factory.mktemp("val_mini")
    subprocess.run([sonar_binary, "dataset", "make", "--split", "val_mini", "--out", str(out)],
                   check=True, capture_output=True)
    return out / "val_mini.json.gz"


@pytest.fixture(scope="session")
def cli_run(sonar_binary, val_mini, tmp_path_factory):
    """`sonar eval` of the sonar agent on the first 20 val_mini episodes: {episode_id: line}."""
    out = tmp_path_factory.mktemp("cli_eval")
    subprocess.run([sonar_binary, "eval", "--dataset", str(val_mini), "--agent", "sonar",
                    "--episodes", "20", "--jobs", "2", "--no-progress", "--out", str(out)],
                   check=True, capture_output=True)
    lines = (out / "episodes.jsonl").read_text().splitlines()
    return {json.loads(line)["episode_id"]: line for line in lines}
