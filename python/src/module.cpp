// The `sonar._core` extension (docs/python.md): the scene, the simulator, the agents, the
// episode datasets and the evaluation runner, as Python objects over the C++ ones. Images go to
// Python as numpy copies; an observation handed back to an agent is the C++ one, not a copy.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/sonar/agent_factory.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/eval/dataset.hpp"
#include "sonar/eval/episode_session.hpp"
#include "sonar/eval/runner.hpp"
#include "sonar/policy/sonar_agent.hpp"
#include "sonar/sim/scene_io.hpp"
#include "sonar/sim/simulator.hpp"

namespace py = pybind11;

namespace sonar::python {
namespace {

/// JSON to Python through the json module: exactly what a results line parses to.
py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

/// A goal category given by name ("toilet") or by id (0..20).
int goalCategory(const py::handle& category, const std::string& field) {
  if (py::isinstance<py::str>(category)) {
    const std::string name = category.cast<std::string>();
    const auto id = core::labelId(name);
    if (!id || !core::isGoalCategory(*id))
      throw core::InputError(field, "", "unknown goal category '" + name + "'");
    return *id;
  }
  if (py::isinstance<py::int_>(category) && !py::isinstance<py::bool_>(category)) {
    const long id = category.cast<long>();
    if (id < 0 || id >= core::kNumGoalCategories)
      throw core::InputError(field, "",
                             "expected a goal category id 0.." +
                                 std::to_string(core::kNumGoalCategories - 1) + ", got " +
                                 std::to_string(id));
    return static_cast<int>(id);
  }
  throw core::InputError(field, "", "expected a category name or id");
}

core::Action actionFrom(const py::handle& action) {
  if (py::isinstance<py::str>(action)) {
    const std::string name = action.cast<std::string>();
    if (const auto a = core::actionFromName(name)) return *a;
    throw core::InputError(
        "action", "", "expected STOP, MOVE_FORWARD, TURN_LEFT or TURN_RIGHT, got '" + name + "'");
  }
  if (py::isinstance<py::int_>(action) && !py::isinstance<py::bool_>(action)) {
    const long id = action.cast<long>();
    if (id < 0 || id > 3)
      throw core::InputError("action", "", "expected an action id 0..3, got " + std::to_string(id));
    return static_cast<core::Action>(id);
  }
  throw core::InputError("action", "", "expected an action id or name");
}

/// An image as a numpy copy: H x W, or H x W x C with `channels` > 1 or keep_channel_axis. An
/// empty image (RGB switched off) is 0 x 0 with the same number of axes and `channels`.
template <typename T>
py::array_t<T> imageArray(const core::Image<T>& image, bool keep_channel_axis, int channels = 1) {
  std::vector<py::ssize_t> shape{image.height, image.width};
  if (keep_channel_axis || channels > 1) shape.push_back(image.empty() ? channels : image.channels);
  py::array_t<T> out(shape);
  if (!image.data.empty())
    std::memcpy(out.mutable_data(), image.data.data(), image.data.size() * sizeof(T));
  return out;
}

template <typename Matrix>
py::array layerArray(const Matrix& m) {
  using T = typename Matrix::Scalar;
  py::array_t<T> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  if (m.size() > 0) std::memcpy(out.mutable_data(), m.data(), sizeof(T) * m.size());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Scene and simulator

struct PyScene {
  std::shared_ptr<const sim::Scene> scene;
  std::string path;
};

/// A simulator whose observations Python may hold: each reset or step makes the previous
/// observation stale (its buffers are reused), which `serial` tells.
struct PySimulator {
  explicit PySimulator(const sim::SimulatorConfig& config) : sim(config) {}
  sim::Simulator sim;
  std::shared_ptr<const sim::Scene> scene;
  std::uint64_t serial = 0;
  bool started = false;
};

/// An observation of a simulator at one step. Its arrays are copies; the agent reads the C++
/// observation itself, valid until the simulator moves on.
struct PyObservation {
  std::shared_ptr<PySimulator> simulator;
  std::uint64_t serial = 0;
  const core::Observation& get() const {
    if (simulator->serial != serial)
      throw std::runtime_error(
          "this observation is stale: the simulator has stepped since; keep the arrays you need "
          "(they are copies), not the observation");
    return simulator->sim.observation();
  }
};

PyObservation currentObservation(const std::shared_ptr<PySimulator>& s) { return {s, s->serial}; }

/// The keys of an observation as a mapping (docs/python.md).
const std::vector<std::string>& observationKeys() {
  static const std::vector<std::string> keys = {"rgb",        "depth",   "semantic", "gps",
                                                "gps_height", "compass", "collided", "step"};
  return keys;
}

/// observation[key]: images as numpy copies (rgb H x W x 3 uint8, depth H x W x 1 float32 [m],
/// semantic H x W int32 instance ids), gps as a (2,) array (forward, left) [m], gps_height
/// (the 3-D GPS's height above the start) [m], compass [rad].
py::object observationItem(const core::Observation& x, const std::string& key) {
  if (key == "rgb") return imageArray(x.rgb, true, 3);
  if (key == "depth") return imageArray(x.depth, true);
  if (key == "semantic") return imageArray(x.ground_truth.object_id, false);
  if (key == "gps") {
    py::array_t<double> a(2);
    a.mutable_at(0) = x.gps_m.x();
    a.mutable_at(1) = x.gps_m.y();
    return std::move(a);
  }
  if (key == "gps_height") return py::float_(x.gps_height_m);
  if (key == "compass") return py::float_(x.compass_rad);
  if (key == "collided") return py::bool_(x.collided);
  if (key == "step") return py::int_(x.step);
  throw py::key_error(key);
}

Eigen::Vector2d point2(const std::vector<double>& p, const std::string& field) {
  if (p.size() != 2) throw core::InputError(field, "", "expected (x, y) in metres");
  return {p[0], p[1]};
}

// ---------------------------------------------------------------------------------------------
// Observations from numpy arrays (the habitat adapter, or a user's own sensors)

template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> arrayOf(const py::dict& d,
                                                                  const char* key) {
  const py::object value = d[key];
  const py::array raw = py::array::ensure(value);
  if (!raw) throw core::InputError(std::string("observation['") + key + "']", "", "not an array");
  if (!py::isinstance<py::array_t<T>>(raw) &&
      !(std::is_floating_point<T>::value && raw.dtype().kind() == 'f') &&
      !(std::is_integral<T>::value && (raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u')))
    throw core::InputError(std::string("observation['") + key + "']", "",
                           std::string("expected dtype ") +
                               py::str(py::dtype::of<T>()).cast<std::string>() + ", got " +
                               py::str(raw.dtype()).cast<std::string>());
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(raw);
}

/// An H x W (or H x W x 1) image of T from observation[key], checked against the expected size
/// (0: any).
template <typename T>
core::Image<T> imageFrom(const py::dict& d, const char* key, int channels, int width, int height) {
  const auto a = arrayOf<T>(d, key);
  const std::string field = std::string("observation['") + key + "']";
  const bool ok = (channels == 1 && (a.ndim() == 2 || (a.ndim() == 3 && a.shape(2) == 1))) ||
                  (channels > 1 && a.ndim() == 3 && a.shape(2) == channels);
  if (!ok)
    throw core::InputError(
        field, "",
        "expected shape (H, W" + std::string(channels == 1 ? "[, 1]" : ", 3") + "), got " +
            py::str(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))
                .cast<std::string>());
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  if ((width > 0 && w != width) || (height > 0 && h != height))
    throw core::InputError(field, "",
                           "expected " + std::to_string(height) + " x " + std::to_string(width) +
                               " pixels (the other images' size), got " + std::to_string(h) +
                               " x " + std::to_string(w));
  core::Image<T> img(w, h, channels);
  std::memcpy(img.data.data(), a.data(), img.data.size() * sizeof(T));
  return img;
}

double scalarFrom(const py::dict& d, const char* key) {
  const auto a = arrayOf<double>(d, key);
  if (a.size() != 1)
    throw core::InputError(std::string("observation['") + key + "']", "",
                           "expected one number, got " + std::to_string(a.size()));
  return a.data()[0];
}

core::Observation observationFrom(const py::dict& d, int step) {
  core::Observation o;
  if (!d.contains("depth")) throw core::InputError("observation", "depth", "missing");
  o.depth = imageFrom<float>(d, "depth", 1, 0, 0);
  const int w = o.depth.width, h = o.depth.height;
  if (d.contains("rgb")) o.rgb = imageFrom<std::uint8_t>(d, "rgb", 3, w, h);
  if (!d.contains("gps")) throw core::InputError("observation", "gps", "missing");
  const auto gps = arrayOf<double>(d, "gps");
  if (gps.size() != 2)
    throw core::InputError("observation['gps']", "", "expected 2 numbers (forward, left) [m]");
  o.gps_m = {gps.data()[0], gps.data()[1]};
  if (d.contains("gps_height")) o.gps_height_m = scalarFrom(d, "gps_height");
  if (!d.contains("compass")) throw core::InputError("observation", "compass", "missing");
  o.compass_rad = scalarFrom(d, "compass");
  o.collided = d.contains("collided") && py::bool_(d["collided"]);
  o.step = d.contains("step") ? py::int_(d["step"]).cast<int>() : step;
  // Ground truth for the simulated perception backends only (DESIGN.md §3).
  auto& t = o.ground_truth;
  if (d.contains("object_id")) t.object_id = imageFrom<std::int32_t>(d, "object_id", 1, w, h);
  if (d.contains("object_label"))
    t.object_label = imageFrom<std::int32_t>(d, "object_label", 1, w, h);
  if (d.contains("room_id")) t.room_id = imageFrom<std::int32_t>(d, "room_id", 1, w, h);
  if (d.contains("room_type")) t.room_type = imageFrom<std::int32_t>(d, "room_type", 1, w, h);
  const auto fill = [w, h](core::ImageI32& img) {
    if (img.empty()) img = core::ImageI32(w, h, 1, -1);
  };
  fill(t.object_id);
  fill(t.object_label);
  fill(t.room_id);
  fill(t.room_type);
  return o;
}

// ---------------------------------------------------------------------------------------------
// Agents

struct PyAgent {
  std::unique_ptr<policy::Agent> agent;
  nlohmann::json run_config;
  int goal = -1;
  int steps = 0;           // actions since reset, for observations that do not say
  double last_act_ms = 0;  // the C++ act() alone, timed inside the binding
};

/// The maps project pixels through the agent's camera: images of another size would land in
/// the wrong cells.
void checkCameraSize(const PyAgent& a, const core::ImageF32& depth) {
  const auto* s = dynamic_cast<const policy::SonarAgent*>(a.agent.get());
  if (!s) return;
  const core::CameraConfig& c = s->mapBuilder().config().camera;
  if (depth.width != c.width_px || depth.height != c.height_px)
    throw core::InputError("observation['depth']", "",
                           "expected the agent camera's " + std::to_string(c.height_px) + " x " +
                               std::to_string(c.width_px) + " pixels, got " +
                               std::to_string(depth.height) + " x " + std::to_string(depth.width));
}

/// Runs the agent's act() without the GIL and times it.
core::Action timedAct(PyAgent& a, const core::Observation& o) {
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  const core::Action action = a.agent->act(o);
  a.last_act_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return action;
}

apps::AgentOptions agentOptions(const std::string& name, const std::optional<std::string>& config,
                                const std::vector<std::string>& disable,
                                const std::optional<std::string>& detector,
                                const std::string& profile, const std::optional<std::string>& tpm,
                                const std::optional<std::string>& perception,
                                const std::optional<std::string>& perception_config) {
  apps::AgentOptions o;
  o.agent = name;
  o.disabled = disable;
  o.detector = detector.value_or("");
  o.profile = profile;
  o.tpm_checkpoint = tpm.value_or("");
  o.config_file = config.value_or("");
  o.perception_url = perception.value_or("");
  o.perception_config = perception_config.value_or("");
  return o;
}

py::dict agentMaps(const PyAgent& a) {
  const auto* s = dynamic_cast<const policy::SonarAgent*>(a.agent.get());
  if (!s) throw core::InputError("agent", "", "the " + a.agent->name() + " agent keeps no maps");
  const mapping::FusionMaps& m = s->mapBuilder().maps();
  py::dict out;
  out["origin"] = py::make_tuple(m.geometry.origin().x(), m.geometry.origin().y());
  out["resolution"] = m.geometry.resolution();
  out["obstacle"] = layerArray(m.obstacle);
  out["explored"] = layerArray(m.explored);
  out["frontier"] = layerArray(m.frontier);
  out["target_semantic"] = layerArray(m.target_semantic);
  out["target_confidence"] = layerArray(m.target_confidence);
  out["multi_label"] = layerArray(m.multi_label);
  out["multi_confidence"] = layerArray(m.multi_confidence);
  out["value"] = layerArray(m.value);
  out["value_confidence"] = layerArray(m.value_confidence);
  // The TPM's predicted target points of the last frontier choice, and the distance from every
  // cell to the nearest of them (what DAR's TPM term reads), +inf before the first prediction.
  const auto& points = s->lastChoice().predicted_m;
  py::array_t<double> pts({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  for (std::size_t i = 0; i < points.size(); ++i) {
    pts.mutable_at(i, 0) = points[i].x();
    pts.mutable_at(i, 1) = points[i].y();
  }
  out["tpm_points"] = pts;
  const core::GridGeometry& g = m.geometry;
  py::array_t<float> dist({static_cast<py::ssize_t>(g.rows()), static_cast<py::ssize_t>(g.cols())});
  float* d = dist.mutable_data();
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      const Eigen::Vector2d p = g.position({r, c});
      double best = std::numeric_limits<double>::infinity();
      for (const auto& q : points) best = std::min(best, (p - q).norm());
      d[static_cast<std::size_t>(r) * g.cols() + c] = static_cast<float>(best);
    }
  }
  out["tpm_distance"] = dist;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Datasets and episodes

struct PyDataset {
  eval::EpisodeDataset dataset;
  std::string path;
  std::unique_ptr<eval::SceneCache> cache;
};

const eval::Episode& episodeAt(const PyDataset& d, long index) {
  const long n = static_cast<long>(d.dataset.episodes.size());
  if (index < 0) index += n;
  if (index < 0 || index >= n)
    throw py::index_error("episode " + std::to_string(index) + " of " + std::to_string(n));
  return d.dataset.episodes[static_cast<std::size_t>(index)];
}

py::dict episodeDict(const PyDataset& d, const eval::Episode& e) {
  py::dict out;
  out["episode_id"] = e.episode_id;
  out["scene_id"] = e.scene_id;
  out["scene_path"] = d.dataset.scenePath(e);
  out["object_category"] = e.object_category;
  out["start_position"] = py::make_tuple(e.start_position.x(), e.start_position.y());
  out["start_yaw"] = e.start_yaw_rad;
  out["geodesic_distance"] = e.geodesic_distance_m;
  out["euclidean_distance"] = e.euclidean_distance_m;
  return out;
}

struct PySession {
  std::shared_ptr<PyDataset> dataset;
  std::shared_ptr<PySimulator> simulator;
  std::unique_ptr<eval::EpisodeSession> session;
};

/// The agent_info of a results line: of a sonar.Agent, or of an adapter holding one as `agent`
/// (sonar.habitat.SonarAgent); none for no agent.
nlohmann::json agentInfo(const py::object& agent) {
  if (agent.is_none()) return nlohmann::json::object();
  if (py::isinstance<PyAgent>(agent)) return agent.cast<PyAgent&>().agent->episodeInfo();
  if (py::hasattr(agent, "agent") && py::isinstance<PyAgent>(agent.attr("agent")))
    return agent.attr("agent").cast<PyAgent&>().agent->episodeInfo();
  throw core::InputError("agent", "", "expected a sonar.Agent (or an adapter of one)");
}

}  // namespace
}  // namespace sonar::python

PYBIND11_MODULE(_core, m) {
  using namespace sonar;
  using namespace sonar::python;
  m.doc() = "SONAR object-goal navigation: simulator, agents and benchmark (docs/python.md)";

  static py::exception<core::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });

  m.def("goal_categories", &core::goalCategories, "The 21 goal categories; the id is the index");
  m.def("object_labels", &core::objectLabels, "Every object label; the id is the index");
  m.def("room_types", &core::roomTypeNames, "Room type names; the id is the index");
  m.def("default_tpm_checkpoint", &apps::defaultTpmCheckpoint,
        "The committed TPM checkpoint of the source tree this module was built from");
  m.def(
      "episode_seed",
      [](std::uint64_t run_seed, const std::string& episode_id) {
        return eval::episodeSeed(run_seed, episode_id);
      },
      py::arg("run_seed"), py::arg("episode_id"), "The agent seed `sonar eval` uses");

  py::class_<PyScene>(m, "Scene")
      .def_static(
          "load",
          [](const std::string& path) {
            return PyScene{std::make_shared<const sim::Scene>(sim::loadScene(path)), path};
          },
          py::arg("path"))
      .def_property_readonly("name", [](const PyScene& s) { return s.scene->name; })
      .def_property_readonly("path", [](const PyScene& s) { return s.path; })
      .def_property_readonly("rooms", [](const PyScene& s) { return s.scene->rooms.size(); })
      .def_property_readonly("objects", [](const PyScene& s) { return s.scene->objects.size(); })
      .def_property_readonly("floor_area", [](const PyScene& s) { return s.scene->floorArea(); })
      .def_property_readonly("bounds",
                             [](const PyScene& s) {
                               const auto [lo, hi] = s.scene->bounds();
                               return py::make_tuple(lo.x(), lo.y(), hi.x(), hi.y());
                             })
      .def("__repr__", [](const PyScene& s) { return "<sonar.Scene " + s.scene->name + ">"; });

  py::class_<PyObservation> observation_class(m, "Observation",
                                              "One frame: a read-only mapping (and attributes) "
                                              "rgb, depth, semantic, gps, gps_height, compass, "
                                              "collided, step, each a numpy copy or a number");
  for (const std::string& key : observationKeys()) {
    observation_class.def_property_readonly(
        key.c_str(), [key](const PyObservation& o) { return observationItem(o.get(), key); });
  }
  observation_class
      .def("__getitem__", [](const PyObservation& o,
                             const std::string& key) { return observationItem(o.get(), key); })
      .def("__contains__",
           [](const PyObservation&, const std::string& key) {
             const auto& keys = observationKeys();
             return std::find(keys.begin(), keys.end(), key) != keys.end();
           })
      .def("__iter__", [](const PyObservation&) { return py::iter(py::cast(observationKeys())); })
      .def("__len__", [](const PyObservation&) { return observationKeys().size(); })
      .def("keys", [](const PyObservation&) { return observationKeys(); })
      .def(
          "to_dict",
          [](const PyObservation& o) {
            const core::Observation& x = o.get();
            py::dict d;
            for (const std::string& key : observationKeys()) {
              if (key == "rgb" && x.rgb.empty()) continue;
              d[key.c_str()] = observationItem(x, key);
            }
            d["object_id"] = imageArray(x.ground_truth.object_id, false);
            d["object_label"] = imageArray(x.ground_truth.object_label, false);
            d["room_id"] = imageArray(x.ground_truth.room_id, false);
            d["room_type"] = imageArray(x.ground_truth.room_type, false);
            return d;
          },
          "Every field as numpy copies: the sensors (no rgb when it is off), and the simulated "
          "perception's ground truth (object_id, object_label, room_id, room_type)");

  py::class_<PySimulator, std::shared_ptr<PySimulator>>(m, "Simulator")
      .def(py::init([](const std::optional<PyScene>& scene, bool rgb, int threads) {
             if (threads < 1) throw core::InputError("threads", "", "expected a positive integer");
             sim::SimulatorConfig c;
             c.renderer.rgb = rgb;
             c.renderer.threads = threads;
             auto s = std::make_shared<PySimulator>(c);
             if (scene) s->scene = scene->scene;
             return s;
           }),
           py::arg("scene") = py::none(), py::arg("rgb") = true, py::arg("threads") = 2,
           "A simulator for `scene` (None: for Dataset.start, which brings the episode's scene)")
      .def(
          "reset",
          [](const std::shared_ptr<PySimulator>& s, const std::vector<double>& position, double yaw,
             const py::object& category) {
            core::Pose2 start;
            start.position_m = point2(position, "position");
            start.yaw_rad = yaw;
            const int goal = category.is_none() ? -1 : goalCategory(category, "category");
            if (!s->scene) throw core::InputError("reset", "", "this simulator has no scene");
            {
              py::gil_scoped_release release;
              s->sim.reset(s->scene, start, goal);
            }
            ++s->serial;
            s->started = true;
            return currentObservation(s);
          },
          py::arg("position"), py::arg("yaw") = 0.0, py::arg("category") = py::none(),
          "Starts an episode at a world pose (x, y) [m], yaw [rad]; returns the first observation")
      .def(
          "step",
          [](const std::shared_ptr<PySimulator>& s, const py::object& action) {
            if (!s->started) throw core::InputError("step", "", "call reset() first");
            const core::Action a = actionFrom(action);
            {
              py::gil_scoped_release release;
              s->sim.step(a);
            }
            ++s->serial;
            return currentObservation(s);
          },
          py::arg("action"))
      .def_property_readonly("observation",
                             [](const std::shared_ptr<PySimulator>& s) {
                               if (!s->started)
                                 throw core::InputError("observation", "", "call reset() first");
                               return currentObservation(s);
                             })
      .def_property_readonly("pose",
                             [](const PySimulator& s) {
                               const core::Pose2 p = s.sim.pose();
                               return py::make_tuple(p.position_m.x(), p.position_m.y(), p.yaw_rad);
                             })
      .def_property_readonly("collided",
                             [](const PySimulator& s) { return s.sim.observation().collided; })
      .def_property_readonly("stopped", [](const PySimulator& s) { return s.sim.stopped(); })
      .def_property_readonly("steps", [](const PySimulator& s) { return s.sim.steps(); })
      .def_property_readonly("path_length", [](const PySimulator& s) { return s.sim.pathLength(); })
      .def_property_readonly("collisions", [](const PySimulator& s) { return s.sim.collisions(); });

  py::class_<PyAgent>(m, "Agent")
      .def(
          "reset",
          [](PyAgent& a, const py::object& category, std::uint64_t seed) {
            a.goal = goalCategory(category, "category");
            a.steps = 0;
            a.agent->reset(a.goal, seed);
          },
          py::arg("category"), py::arg("seed") = 0)
      .def(
          "act",
          [](PyAgent& a, const py::object& observation) {
            if (a.goal < 0) throw core::InputError("act", "", "call reset() first");
            core::Action action;
            if (py::isinstance<PyObservation>(observation)) {
              action = timedAct(a, observation.cast<const PyObservation&>().get());
            } else if (py::isinstance<py::dict>(observation)) {
              core::Observation o = observationFrom(observation.cast<py::dict>(), a.steps);
              o.goal_category = a.goal;
              checkCameraSize(a, o.depth);
              action = timedAct(a, o);
            } else {
              throw core::InputError("observation", "",
                                     "expected a sonar.Observation or a dict of numpy arrays");
            }
            ++a.steps;
            return static_cast<int>(action);
          },
          py::arg("observation"),
          "The next action id (0 STOP, 1 MOVE_FORWARD, 2 TURN_LEFT, 3 TURN_RIGHT)")
      .def_property_readonly("name", [](const PyAgent& a) { return a.agent->name(); })
      .def_property_readonly(
          "last_act_ms", [](const PyAgent& a) { return a.last_act_ms; },
          "Wall time of the last act() in C++ alone [ms] (the Python call's overhead is the rest)")
      .def_property_readonly("uses_rgb", [](const PyAgent& a) { return a.agent->usesRgb(); })
      .def_property_readonly(
          "camera",
          [](const PyAgent& a) -> py::object {
            const auto* s = dynamic_cast<const policy::SonarAgent*>(a.agent.get());
            if (!s) return py::none();
            const core::CameraConfig& c = s->mapBuilder().config().camera;
            py::dict d;
            d["width"] = c.width_px;
            d["height"] = c.height_px;
            d["hfov_deg"] = c.hfov_deg;
            d["height_m"] = c.height_m;
            d["min_depth"] = c.min_depth_m;
            d["max_depth"] = c.max_depth_m;
            return std::move(d);
          },
          "The camera the agent's maps assume (images must have its size); None for agents "
          "without maps")
      .def_property_readonly("config", [](const PyAgent& a) { return toPython(a.run_config); })
      .def("episode_info", [](const PyAgent& a) { return toPython(a.agent->episodeInfo()); })
      .def("maps", &agentMaps,
           "The agent's maps as numpy copies: obstacle, explored, frontier, target_semantic, "
           "target_confidence, multi_label, multi_confidence, value, value_confidence, "
           "tpm_points, tpm_distance; origin and resolution of the grid");

  m.def(
      "make_agent",
      [](const std::string& name, const std::optional<std::string>& config,
         const std::vector<std::string>& disable, const std::optional<std::string>& detector,
         const std::string& profile, const std::optional<std::string>& tpm,
         const std::optional<std::string>& perception,
         const std::optional<std::string>& perception_config) {
        if (name == "oracle")
          throw core::InputError("agent", "",
                                 "the oracle reads the simulator's ground truth; run it with "
                                 "sonar.evaluate");
        const apps::AgentOptions o = agentOptions(name, config, disable, detector, profile, tpm,
                                                  perception, perception_config);
        const apps::AgentSetup setup = apps::makeAgent(o);
        auto a = std::make_unique<PyAgent>();
        a->agent = setup.factory(eval::Privileged{});
        a->run_config = setup.run_config;
        return a;
      },
      py::arg("name") = "sonar", py::arg("config") = py::none(),
      py::arg("disable") = std::vector<std::string>{}, py::arg("detector") = py::none(),
      py::arg("profile") = "default", py::arg("tpm") = py::none(),
      py::arg("perception") = py::none(), py::arg("perception_config") = py::none());

  py::class_<PyDataset, std::shared_ptr<PyDataset>>(m, "Dataset")
      .def("__len__", [](const PyDataset& d) { return d.dataset.episodes.size(); })
      .def("__getitem__",
           [](const PyDataset& d, long i) { return episodeDict(d, episodeAt(d, i)); })
      .def_property_readonly("path", [](const PyDataset& d) { return d.path; })
      .def_property_readonly("info", [](const PyDataset& d) { return toPython(d.dataset.info); })
      .def(
          "scene",
          [](const PyDataset& d, long i) {
            const eval::Episode& e = episodeAt(d, i);
            return PyScene{d.cache->get(e).scene, d.dataset.scenePath(e)};
          },
          py::arg("index"))
      .def(
          "start",
          [](const std::shared_ptr<PyDataset>& d, long i,
             const std::shared_ptr<PySimulator>& simulator, std::uint64_t seed, int max_steps) {
            if (max_steps < 1)
              throw core::InputError("max_steps", "", "expected a positive integer");
            eval::EpisodeRules rules;
            rules.seed = seed;
            rules.max_steps = max_steps;
            auto s = std::make_unique<PySession>();
            s->dataset = d;
            s->simulator = simulator;
            const eval::Episode& e = episodeAt(*d, i);
            {
              py::gil_scoped_release release;
              s->session =
                  std::make_unique<eval::EpisodeSession>(e, *d->cache, simulator->sim, rules);
            }
            simulator->scene = s->session->assets().scene;
            simulator->started = true;
            ++simulator->serial;
            return s;
          },
          py::arg("index"), py::arg("simulator"), py::arg("seed") = 0, py::arg("max_steps") = 500,
          "Starts episode `index` on `simulator` as `sonar eval` plays it");

  py::class_<PySession>(m, "EpisodeSession")
      .def_property_readonly("observation",
                             [](const PySession& s) { return currentObservation(s.simulator); })
      .def_property_readonly("goal", [](const PySession& s) { return s.session->goal(); })
      .def_property_readonly(
          "category", [](const PySession& s) { return s.session->episode().object_category; })
      .def_property_readonly("agent_seed",
                             [](const PySession& s) { return s.session->agentSeed(); })
      .def_property_readonly("done", [](const PySession& s) { return s.session->done(); })
      .def(
          "step",
          [](PySession& s, const py::object& action) {
            const core::Action a = actionFrom(action);
            {
              py::gil_scoped_release release;
              s.session->step(a);
            }
            ++s.simulator->serial;
            return currentObservation(s.simulator);
          },
          py::arg("action"))
      .def(
          "result",
          [](const PySession& s, const py::object& agent) {
            return toPython(eval::resultToJson(s.session->result(agentInfo(agent))));
          },
          py::arg("agent") = py::none(), "The episode's results line as a dict")
      .def(
          "result_line",
          [](const PySession& s, const py::object& agent) {
            return eval::resultToJson(s.session->result(agentInfo(agent))).dump();
          },
          py::arg("agent") = py::none(), "The line `sonar eval` writes to episodes.jsonl");

  m.def(
      "load_dataset",
      [](const std::string& path) {
        auto d = std::make_shared<PyDataset>();
        d->dataset = eval::loadDataset(path);
        d->path = path;
        d->cache = std::make_unique<eval::SceneCache>(d->dataset, sim::SimulatorConfig{}.body);
        return d;
      },
      py::arg("path"));

  m.def(
      "_evaluate",
      [](const std::string& dataset, const std::string& agent, const std::string& out, int episodes,
         int jobs, const std::optional<std::string>& shard, std::uint64_t seed, int max_steps,
         const std::vector<std::string>& disable, const std::optional<std::string>& config,
         const std::optional<std::string>& detector, const std::optional<std::string>& tpm,
         bool resume, const std::optional<std::string>& perception,
         const std::optional<std::string>& perception_config) {
        apps::RunFlags flags;
        flags.episodes = episodes;
        flags.jobs = jobs;
        flags.seed = seed;
        flags.max_steps = max_steps;
        flags.shard = shard.value_or("");
        flags.resume = resume;
        flags.no_progress = true;
        eval::RunnerConfig rc;
        rc.out_dir = out;
        rc.agent_name = agent;
        rc.disabled = disable;
        apps::applyRunFlags(flags, rc);
        apps::AgentOptions o = agentOptions(agent, config, disable, detector, "default", tpm,
                                            perception, perception_config);
        const apps::EvalSetup run = apps::setUpEval(o, dataset);
        rc.agent_config = run.agent.run_config;
        eval::RunOutcome outcome;
        {
          py::gil_scoped_release release;
          eval::clearStopRequest();
          outcome = eval::runEvaluation(run.dataset, run.agent.factory, rc);
        }
        return toPython(outcome.summary);
      },
      py::arg("dataset"), py::arg("agent"), py::arg("out"), py::arg("episodes"), py::arg("jobs"),
      py::arg("shard"), py::arg("seed"), py::arg("max_steps"), py::arg("disable"),
      py::arg("config"), py::arg("detector"), py::arg("tpm"), py::arg("resume"),
      py::arg("perception"), py::arg("perception_config"));
}
