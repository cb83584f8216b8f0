"""The SONAR agent as a habitat-lab agent: ``habitat.Benchmark(config).evaluate(SonarAgent())``.

habitat-lab is not imported here (nor needed): ``SonarAgent`` has the two methods of
``habitat.Agent`` (``reset()`` and ``act(observations)``), which is all ``Benchmark`` calls.
It turns habitat's ObjectNav observations into the agent's conventions; each convention, with
the habitat-lab source it comes from, is in docs/python.md:

- ``rgb``: (H, W, 3) uint8, as is.
- ``depth``: (H, W, 1) float32, habitat's ``normalize_depth`` default (``(d - min) / (max -
  min)`` after clipping to [min_depth, max_depth]) or metres (``depth="metres"``); planar depth
  in both, as ours.
- ``gps``: (2,) float32, ``[forward, right]`` of the episode start's frame in metres (habitat:
  ``[-z, x]`` of the start frame, -z forward, +x right); ours is (forward, left): y = -gps[1].
  With habitat's ``gps_sensor.dimensionality: 3`` it is (3,), ``[x, y, z]`` of the start frame
  (+y up): forward = -z, left = -x, and y is the height the agent tracks floors with
  (``gps_height``; docs/agent.md, "Floors").
- ``compass``: (1,) float32, the heading relative to the start, positive to the left, wrapped
  to (-pi, pi]: the same as ours.
- ``objectgoal``: (1,) int64, ``category_to_task_category_id[category]`` of the dataset; pass
  that table as ``categories`` (default: MP3D's 21 ids, which are our goal ids).
- actions: ids 0 STOP, 1 MOVE_FORWARD, 2 TURN_LEFT, 3 TURN_RIGHT (habitat's ObjectNav order);
  ``act`` returns ``{"action": id}``.

Perception: pass ``perception="http://host:port"`` for the real detector and VLM services
(docs/real-models.md), or, for a perfect-semantics run, habitat's ``semantic`` sensor (instance
ids) with ``semantic_categories={instance id: category name}`` from the scene's annotations:
the simulated detector then reads those ids as its ground truth (``detector="clean"`` for no
noise).
"""

import math

import sonar

#: habitat's ObjectNav action ids.
HABITAT_ACTIONS = {"STOP": 0, "MOVE_FORWARD": 1, "TURN_LEFT": 2, "TURN_RIGHT": 3}

#: ``category_to_task_category_id`` of habitat's MP3D ObjectNav datasets (habitat-lab,
#: habitat/tasks/nav/semantic_constants.py): the same names and ids as sonar.goal_categories().
MP3D_CATEGORIES = {name: i for i, name in enumerate(sonar.goal_categories())}
#: The HM3D ObjectNav datasets' table (same source).
HM3D_CATEGORIES = {"chair": 0, "bed": 1, "plant": 2, "toilet": 3, "tv_monitor": 4, "sofa": 5}


class SonarAgent:
    """A ``habitat.Agent`` driving one of our agents (``sonar``, ``frontier``, ``fbe``)."""

    def __init__(self, agent="sonar", categories=None, depth="normalised", min_depth=0.5,
                 max_depth=5.0, semantic_categories=None, seed=0, **agent_options):
        if depth not in ("normalised", "metres"):
            raise sonar.InputError(f"depth: expected 'normalised' or 'metres', got {depth!r}")
        if not max_depth > min_depth >= 0:
            raise sonar.InputError(f"min_depth, max_depth: expected 0 <= min < max, got "
                                   f"{min_depth}, {max_depth}")
        table = MP3D_CATEGORIES if categories is None else categories
        if isinstance(table, (list, tuple)):
            table = {name: i for i, name in enumerate(table)}
        self._category_of_id = {}
        for name, task_id in dict(table).items():
            if name not in MP3D_CATEGORIES:
                raise sonar.InputError(f"categories: unknown goal category {name!r}")
            self._category_of_id[int(task_id)] = name
        self._depth = depth
        self._min_depth = float(min_depth)
        self._max_depth = float(max_depth)
        self._label_of_instance = None
        if semantic_categories is not None:
            labels = {name: i for i, name in enumerate(sonar.object_labels())}
            self._label_of_instance = {int(k): labels.get(v, -1)
                                       for k, v in dict(semantic_categories).items()}
        self._seed = int(seed)
        self._episodes = 0
        self._next_seed = None
        self._steps = 0
        self.agent = sonar.make_agent(agent, **agent_options)
        self._started = False

    def reset(self, seed=None):
        """Before each episode (habitat calls it without arguments). The agent itself starts at
        the first observation, which names the goal; its seed is ``seed`` or, by default, the
        adapter's seed mixed with the episode count."""
        self._started = False
        self._next_seed = seed
        self._steps = 0

    def act(self, observations):
        goal = observations["objectgoal"]
        goal_id = int(_array(goal).reshape(-1)[0])
        if goal_id not in self._category_of_id:
            raise sonar.InputError(f"observations['objectgoal']: category id {goal_id} is not in "
                                   f"the category table")
        if not self._started:
            seed = self._next_seed
            if seed is None:
                seed = sonar.episode_seed(self._seed, str(self._episodes))
            self.agent.reset(self._category_of_id[goal_id], seed)
            self._episodes += 1
            self._started = True
        action = self.agent.act(self.observation(observations))
        self._steps += 1
        return {"action": action}

    def observation(self, observations):
        """habitat's observation dict in the agent's conventions (a dict for Agent.act)."""
        np = _numpy()
        depth = np.asarray(observations["depth"], dtype=np.float32)
        if depth.ndim == 3 and depth.shape[2] == 1:
            depth = depth[:, :, 0]
        if depth.ndim != 2:
            raise sonar.InputError(f"observations['depth']: expected shape (H, W, 1), got "
                                   f"{depth.shape}")
        if self._depth == "normalised":
            depth = np.float32(self._min_depth) + depth * np.float32(self._max_depth -
                                                                      self._min_depth)
        gps = _array(observations["gps"]).reshape(-1)
        if gps.shape not in ((2,), (3,)):
            raise sonar.InputError(f"observations['gps']: expected 2 or 3 numbers, got "
                                   f"{gps.shape}")
        compass = _array(observations["compass"]).reshape(-1)
        if compass.shape != (1,):
            raise sonar.InputError(f"observations['compass']: expected 1 number, got "
                                   f"{compass.shape}")
        if gps.shape == (3,):
            gps, height = np.array([-float(gps[2]), float(gps[0])]), float(gps[1])
        else:
            height = None
        out = {
            "depth": depth,
            "gps": np.array([float(gps[0]), -float(gps[1])]),
            "compass": _wrap(float(compass[0])),
            "step": self._steps,
        }
        if height is not None:
            out["gps_height"] = height
        if "rgb" in observations:
            out["rgb"] = np.asarray(observations["rgb"])[:, :, :3]
        if self._label_of_instance is not None and "semantic" in observations:
            ids = np.asarray(observations["semantic"]).astype(np.int32)
            if ids.ndim == 3:
                ids = ids[:, :, 0]
            # One look-up per distinct id of the frame; ids not in the table show no object.
            distinct, inverse = np.unique(ids, return_inverse=True)
            known = np.array([int(i) in self._label_of_instance for i in distinct], dtype=bool)
            table = np.array([self._label_of_instance.get(int(i), -1) for i in distinct],
                             dtype=np.int32)
            out["object_id"] = np.where(known[inverse].reshape(ids.shape), ids, -1).astype(np.int32)
            out["object_label"] = table[inverse].reshape(ids.shape)
        # Not habitat sensors: the room ground truth our simulated VLM reads, when a simulator
        # of ours supplies it (habitat has none; there the VLM service is the way).
        for key in ("room_type", "room_id"):
            if key in observations:
                out[key] = np.asarray(observations[key], dtype=np.int32)
        return out


def _wrap(angle):
    """To (-pi, pi]."""
    a = math.remainder(angle, 2.0 * math.pi)
    return math.pi if a == -math.pi else a


def _numpy():
    import numpy  # only when observations arrive: `import sonar.habitat` needs no numpy

    return numpy


def _array(x):
    return _numpy().asarray(x)
