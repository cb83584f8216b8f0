"""SONAR object-goal navigation from Python: the simulator, the agents and the benchmark.

The C++ objects, as Python objects (docs/python.md):

- ``Scene.load(path)``; ``Simulator(scene, rgb=True, threads=2)`` with ``reset(position, yaw,
  category)`` and ``step(action)``, each returning an ``Observation`` (numpy copies of ``rgb``,
  ``depth``, ``semantic``; ``gps``, ``compass``, ``collided``);
- ``make_agent(name, config=None, disable=(), ...)`` with ``reset(category, seed)``,
  ``act(observation)`` -> action id and ``maps()``;
- ``load_dataset(path)`` and ``Dataset.start(index, simulator)``: an episode played as ``sonar
  eval`` plays it, whatever picks the actions;
- ``evaluate(dataset, agent, out, ...)``: ``sonar eval``, the same files.

Errors in the input raise ``InputError`` (a ``ValueError``) with the CLI's one-line message.
"""

import os as _os

from ._core import (  # noqa: F401  (re-exported)
    Agent,
    Dataset,
    EpisodeSession,
    InputError,
    Observation,
    Scene,
    Simulator,
    episode_seed,
    goal_categories,
    load_dataset,
    object_labels,
    room_types,
)
from . import _core

#: Habitat ObjectNav's action ids (STOP, MOVE_FORWARD, TURN_LEFT, TURN_RIGHT).
STOP, MOVE_FORWARD, TURN_LEFT, TURN_RIGHT = 0, 1, 2, 3
ACTIONS = {"STOP": STOP, "MOVE_FORWARD": MOVE_FORWARD, "TURN_LEFT": TURN_LEFT,
           "TURN_RIGHT": TURN_RIGHT}

_PACKAGE_TPM = _os.path.join(_os.path.dirname(__file__), "models", "tpm.pt")


def default_tpm_checkpoint():
    """The committed TPM checkpoint: the source tree's when it is there (the build tree, so
    that runs record the same path as ``sonar eval``), else the copy installed with the
    package."""
    source = _core.default_tpm_checkpoint()
    if _os.path.exists(source) or not _os.path.exists(_PACKAGE_TPM):
        return source
    return _PACKAGE_TPM


def _tpm(tpm):
    if tpm is not None:
        return tpm
    checkpoint = default_tpm_checkpoint()
    return None if checkpoint == _core.default_tpm_checkpoint() else checkpoint


def make_agent(name="sonar", config=None, disable=(), detector=None, profile="default", tpm=None,
               perception=None, perception_config=None):
    """An agent as ``sonar eval --agent NAME`` makes it: ``sonar``, ``frontier``, ``fbe`` or
    ``random``. ``config``: YAML overrides (configs/sonar.yaml); ``disable``: SONAR components
    (STL, MOL, TPM, VM); ``detector``: the simulated detector preset (default, clean,
    realistic); ``profile``: the house generator profile whose priors the simulated VLM uses;
    ``tpm``: a checkpoint; ``perception``/``perception_config``: the HTTP perception services
    (docs/real-models.md)."""
    return _core.make_agent(name, config, list(disable), detector, profile, _tpm(tpm), perception,
                            perception_config)


def evaluate(dataset, agent="sonar", out="run", episodes=0, jobs=1, shard=None, seed=0,
             max_steps=500, disable=(), config=None, detector=None, tpm=None, resume=False,
             perception=None, perception_config=None):
    """``sonar eval``: runs ``agent`` on the episodes of the dataset file and writes run.json,
    episodes.jsonl, summary.json, summary.md and summary.html into ``out``; returns the
    summary. The same arguments give the same episodes.jsonl as the CLI."""
    if isinstance(dataset, Dataset):
        dataset = dataset.path
    return _core._evaluate(str(dataset), agent, str(out), int(episodes), int(jobs), shard,
                           int(seed), int(max_steps), list(disable), config, detector, _tpm(tpm),
                           bool(resume), perception, perception_config)
