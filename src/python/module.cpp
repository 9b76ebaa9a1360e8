// yamabico_rl._core: the Python face of the ROS-free core (python/yamabico_rl/gym.py builds on it).
// Every C++ exception is turned into a Python one at this boundary; indices, actions, images and
// objects used before they are ready are checked here, so no call can take the interpreter down.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "env_core.h"
#include "yamabico_rl/common/params.h"
#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sonar/som_file.h"

namespace py = pybind11;
using namespace yamabico_rl;
using python::CoreSetup;
using python::EnvCore;

namespace {

// --- configuration ---------------------------------------------------------------------------------------

std::shared_ptr<CoreSetup> makeSetup(const std::string& config_dir, const std::string& map_path,
                                     const std::string& policy_dir, const std::string& train_yaml) {
  auto s = std::make_shared<CoreSetup>();
  if (!policy_dir.empty()) {
    if (!map_path.empty()) throw std::invalid_argument("give a map or a policy (which brings its own map), not both");
    learning::PolicyWithSetup p = learning::loadPolicyWithSetup(policy_dir, config_dir);
    s->setup = p.setup;
    s->map = p.loaded.policy->map();
    s->source = policy_dir;
  } else {
    if (config_dir.empty()) throw std::invalid_argument("config_dir is empty");
    s->setup = learning::loadTrainSetup(config_dir, train_yaml.empty() ? config_dir + "/train.yaml" : train_yaml);
    const std::string map = map_path.empty() ? config_dir + "/maps/default_12x8.map" : map_path;
    sonar::SomExpectation expect;
    expect.max_range = s->setup.sim.sonar.max_range;
    s->map = sonar::loadSomMap(map, expect);
    s->source = config_dir;
  }
  s->setup.train.learn.check();
  s->setup.sim.seed = s->setup.train.seed;  // one seed for everything, as the trainer does
  return s;
}

// --- scenarios -------------------------------------------------------------------------------------------

sim::Scenario makeScenario(const std::vector<double>& robot, const std::vector<double>& target, const py::object& obstacle) {
  if (robot.size() != 3) throw std::invalid_argument("robot must be [x, y, theta]");
  if (target.size() != 2) throw std::invalid_argument("target must be [x, y]");
  sim::Scenario s;
  s.robot = sim::Pose2D{robot[0], robot[1], robot[2]};
  s.target_x = target[0];
  s.target_y = target[1];
  if (!obstacle.is_none()) {
    const py::dict d = obstacle.cast<py::dict>();
    const std::string shape = d.contains("shape") ? d["shape"].cast<std::string>() : "none";
    s.obstacle.shape = sim::parseShape(shape);
    auto num = [&](const char* k, double def) { return d.contains(k) ? d[k].cast<double>() : def; };
    s.obstacle.x = num("x", 0.0);
    s.obstacle.y = num("y", 0.0);
    s.obstacle.theta = num("theta", 0.0);
    if (s.obstacle.shape == sim::Obstacle::Shape::Box) {
      if (!d.contains("size")) throw std::invalid_argument("a box obstacle needs size: [w, h]");
      const auto size = d["size"].cast<std::vector<double>>();
      if (size.size() != 2) throw std::invalid_argument("a box obstacle's size is [w, h]");
      s.obstacle.width = size[0];
      s.obstacle.height = size[1];
    } else if (s.obstacle.shape == sim::Obstacle::Shape::Cylinder) {
      if (!d.contains("diameter")) throw std::invalid_argument("a cylinder obstacle needs a diameter");
      s.obstacle.width = s.obstacle.height = d["diameter"].cast<double>();
    }
  }
  return s;
}

py::dict scenarioDict(const sim::Scenario& s) {
  py::dict d;
  d["robot"] = py::make_tuple(s.robot.x, s.robot.y, s.robot.theta);
  d["target"] = py::make_tuple(s.target_x, s.target_y);
  py::dict o;
  o["shape"] = sim::shapeName(s.obstacle.shape);
  if (s.obstacle.shape != sim::Obstacle::Shape::None) {
    o["x"] = s.obstacle.x;
    o["y"] = s.obstacle.y;
    if (s.obstacle.shape == sim::Obstacle::Shape::Box) {
      o["size"] = py::make_tuple(s.obstacle.width, s.obstacle.height);
      o["theta"] = s.obstacle.theta;
    } else {
      o["diameter"] = s.obstacle.width;
    }
  }
  d["obstacle"] = o;
  return d;
}

// --- images ----------------------------------------------------------------------------------------------

py::array_t<uint8_t> toRgbArray(const cv::Mat& bgr) {
  if (bgr.empty()) throw std::logic_error("no image yet: call reset() first");
  py::array_t<uint8_t> a({bgr.rows, bgr.cols, 3});
  cv::Mat dst(bgr.rows, bgr.cols, CV_8UC3, a.mutable_data());
  cv::cvtColor(bgr, dst, cv::COLOR_BGR2RGB);
  return a;
}

py::array_t<uint8_t> copyArray(const cv::Mat& rgb) {
  py::array_t<uint8_t> a({rgb.rows, rgb.cols, 3});
  cv::Mat dst(rgb.rows, rgb.cols, CV_8UC3, a.mutable_data());
  rgb.copyTo(dst);
  return a;
}

/** A numpy (H, W, 3) uint8 image as a BGR cv::Mat (a copy). */
cv::Mat fromArray(const py::array& image, const std::string& encoding) {
  if (encoding != "rgb8" && encoding != "bgr8") throw std::invalid_argument("encoding must be 'rgb8' or 'bgr8', not '" + encoding + "'");
  if (!py::isinstance<py::array_t<uint8_t>>(image) || image.ndim() != 3 || image.shape(2) != 3 || image.shape(0) < 1 ||
      image.shape(1) < 1) {
    throw std::invalid_argument("the image must be a (height, width, 3) uint8 array");
  }
  const auto a = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
  cv::Mat view(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), CV_8UC3, const_cast<uint8_t*>(a.data()));
  cv::Mat out;
  if (encoding == "rgb8") cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  else out = view.clone();
  return out;
}

// --- a world that refuses to be used before its first reset -----------------------------------------------

class PyWorld {
 public:
  explicit PyWorld(const CoreSetup& s) : world_(s.setup.sim) {}
  void reset(const sim::Scenario& sc) {
    ready_ = false;
    world_.reset(sc);
    ready_ = true;
  }
  sim::World& get() {
    if (!ready_) throw std::logic_error("the world has no scenario yet: call reset(scenario) first");
    return world_;
  }
  bool ready() const { return ready_; }

 private:
  sim::World world_;
  bool ready_ = false;
};

py::dict observationDict(const learning::Observation& o, int first_sonar) {
  py::dict d;
  d["vision"] = o.vision;
  d["sonar"] = o.sonar;
  d["state"] = o.state;
  d["vision_name"] = vision::stateName(o.vision);
  d["zone"] = sonar::zoneName(o.sonar_state.zone);
  d["winner"] = o.sonar_state.winner;
  d["code"] = static_cast<int>(o.sonar_state.code);
  d["ranges"] = o.ranges;
  std::vector<double> front;
  for (int i = 0; i < sonar::kFrontSonars && first_sonar + i < static_cast<int>(o.ranges.size()); ++i) {
    front.push_back(o.ranges[static_cast<size_t>(first_sonar + i)]);
  }
  d["front_ranges"] = front;
  const vision::Detection& t = o.detection;
  py::dict det;
  det["visible"] = t.visible;
  det["cx_norm"] = t.cx_norm;
  det["cy_norm"] = t.cy_norm;
  det["size_measure"] = t.size_measure;
  det["area_norm"] = t.area_norm;
  det["area"] = t.area;
  det["bbox"] = py::make_tuple(t.bbox.x, t.bbox.y, t.bbox.width, t.bbox.height);
  d["detection"] = det;
  return d;
}

/** Plays a fixed list of actions, one per decision, recording what it decided on. */
class ScriptedController : public learning::Controller {
 public:
  ScriptedController(std::vector<int> actions, const sim::World& world) : actions_(std::move(actions)), world_(world) {}
  int act(const learning::Observation& obs, std::mt19937_64&) override {
    const int a = actions_[std::min(next_, actions_.size() - 1)];
    ++next_;
    states.push_back(obs.state);
    const sim::Pose2D p = world_.robotPose();
    poses.push_back({p.x, p.y, p.theta});
    steps.push_back(world_.steps());
    taken.push_back(a);
    return a;
  }
  std::vector<int> states, steps, taken;
  std::vector<std::vector<double>> poses;

 private:
  std::vector<int> actions_;
  size_t next_ = 0;
  const sim::World& world_;
};

/** Uniform random actions among the allowed ones. */
class RandomController : public learning::Controller {
 public:
  explicit RandomController(unsigned mask) {
    for (int a = 0; a < learning::kNumActions; ++a) if (mask & (1u << a)) allowed_.push_back(a);
  }
  int act(const learning::Observation&, std::mt19937_64& rng) override {
    return allowed_[std::uniform_int_distribution<size_t>(0, allowed_.size() - 1)(rng)];
  }

 private:
  std::vector<int> allowed_;
};

void checkAction(int a) {
  if (a < 0 || a >= learning::kNumActions) throw std::out_of_range("action " + std::to_string(a) + " is outside 0..8");
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/** The environment's C++ step with random actions for @p seconds; control periods per second. */
double benchEnvCore(const CoreSetup& s, double seconds, uint64_t seed, long long& steps) {
  EnvCore env(s, false);
  std::mt19937_64 rng(seed);
  RandomController random(s.setup.train.learn.actionMask());
  const learning::Observation none;
  long long episode = 0;
  env.reset(sim::ScenarioGenerator(s.setup.sim, streamSeed(seed, 0, kStreamScenario)).next(), 0);
  float raw[python::kRawSize];
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int i = 0; i < 200; ++i) {
      const python::EnvStep st = env.step(random.act(none, rng));
      env.raw(raw);
      ++steps;
      if (st.outcome != sim::Outcome::None) {
        ++episode;
        env.reset(sim::ScenarioGenerator(s.setup.sim, streamSeed(seed, episode, kStreamScenario)).next(), 0);
      }
    }
    elapsed = secondsSince(t0);
  }
  return steps / elapsed;
}

/** learning::runEpisode with random actions for @p seconds; control periods per second. */
double benchRunEpisode(const CoreSetup& s, double seconds, uint64_t seed, bool decisions, long long& steps) {
  learning::LearnConfig learn = s.setup.train.learn;
  if (!decisions) learn.repeat_until_change = false;
  sim::World world(s.setup.sim);
  learning::Perception perception(s.setup.tracker, sonar::SonarQuantizer(s.map, s.setup.quantizer));
  RandomController random(learn.actionMask());
  long long episode = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    std::mt19937_64 rng(streamSeed(seed, episode, kStreamActions));
    const sim::Scenario sc = sim::ScenarioGenerator(s.setup.sim, streamSeed(seed, episode, kStreamScenario)).next();
    steps += learning::runEpisode(world, perception, sc, random, rng, learn).steps;
    ++episode;
    elapsed = secondsSince(t0);
  }
  return steps / elapsed;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "The yamabico_rl core (simulator, perception, decision rule) for Python; see docs/PYTHON.md.";
  py::register_exception<ParamError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<sim::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  py::register_exception<learning::PolicyError>(m, "PolicyError", PyExc_ValueError);
  py::register_exception<sonar::SomFileError>(m, "MapError", PyExc_ValueError);
  m.attr("SOURCE_DIR") = YAMABICO_SOURCE_DIR;
  m.attr("NUM_ACTIONS") = learning::kNumActions;
  m.attr("NUM_VISION_STATES") = vision::kNumVisionStates;
  m.attr("FRONT_SONARS") = sonar::kFrontSonars;
  m.attr("RAW_SIZE") = python::kRawSize;
  m.attr("STREAM_SCENARIO") = kStreamScenario;
  m.attr("STREAM_ACTIONS") = kStreamActions;
  m.attr("STREAM_EVALUATION") = kStreamEvaluation;
  m.attr("STREAM_NOISE") = kStreamBatchNoise;

  m.def("stream_seed", [](uint64_t seed, uint64_t episode, uint64_t stream) { return streamSeed(seed, episode, stream); },
        py::arg("seed"), py::arg("episode"), py::arg("stream"),
        "The seed of stream `stream` of episode `episode` under `seed` (common/seeds.h).");
  m.def("action_levels", [](int a) { checkAction(a); const auto w = learning::actionLevels(a); return py::make_tuple(w.left, w.right); },
        py::arg("action"), "(left, right) wheel levels of action 0..8.");
  m.def("action_name", [](int a) { checkAction(a); return std::string(learning::actionName(a)); }, py::arg("action"));
  m.def("vision_state_name", [](int v) {
    if (!vision::validState(v)) throw std::out_of_range("vision state " + std::to_string(v) + " is outside 0..10");
    return std::string(vision::stateName(v));
  }, py::arg("state"));

  py::class_<learning::LearnConfig>(m, "LearnConfig", "The decision structure and learning rule (train.yaml's learning/).")
      .def_readonly("alpha", &learning::LearnConfig::alpha)
      .def_readonly("gamma", &learning::LearnConfig::gamma)
      .def_readonly("lambda_", &learning::LearnConfig::lambda)
      .def_readonly("repeat_until_change", &learning::LearnConfig::repeat_until_change)
      .def_readonly("repeat_scope", &learning::LearnConfig::repeat_scope)
      .def_readonly("max_repeat", &learning::LearnConfig::max_repeat)
      .def_readonly("collision_reward", &learning::LearnConfig::collision_reward)
      .def_readonly("step_reward", &learning::LearnConfig::step_reward)
      .def_readonly("timeout_terminal", &learning::LearnConfig::timeout_terminal)
      .def_readonly("reverse_actions", &learning::LearnConfig::reverse_actions)
      .def("action_mask", [](const learning::LearnConfig& c) {
        std::vector<int> mask;
        for (int a = 0; a < learning::kNumActions; ++a) mask.push_back((c.actionMask() >> a) & 1u);
        return mask;
      }, "9 entries, 1 where the action may be chosen (reverse_actions false masks Bw/Bw, Bw/St, St/Bw).");

  py::class_<CoreSetup, std::shared_ptr<CoreSetup>>(m, "Config",
      "The configuration: sim.yaml, tracker.yaml, quantizer.yaml, som.yaml and train.yaml of config_dir and the\n"
      "Kohonen map (default config_dir/maps/default_12x8.map); or a policy directory's recorded config and map.")
      .def(py::init(&makeSetup), py::arg("config_dir"), py::arg("map") = "", py::arg("policy") = "",
           py::arg("train_yaml") = "")
      .def_property_readonly("source", [](const CoreSetup& s) { return s.source; })
      .def_property_readonly("seed", [](const CoreSetup& s) { return s.setup.train.seed; })
      .def_property_readonly("max_steps", [](const CoreSetup& s) { return s.setup.sim.max_steps; })
      .def_property_readonly("control_period", [](const CoreSetup& s) { return s.setup.sim.control_period; })
      .def_property_readonly("camera_width", [](const CoreSetup& s) { return s.setup.sim.camera.width; })
      .def_property_readonly("camera_height", [](const CoreSetup& s) { return s.setup.sim.camera.height; })
      .def_property_readonly("max_range", [](const CoreSetup& s) { return s.setup.sim.sonar.max_range; })
      .def_property_readonly("sonar_count", [](const CoreSetup& s) { return s.setup.sim.sonar.count; })
      .def_property_readonly("field_size", [](const CoreSetup& s) { return s.setup.sim.field.size; })
      .def_property_readonly("sonar_states", [](const CoreSetup& s) { return s.map.nodeCount() + sonar::kNearCodes; })
      .def_property_readonly("states", [](const CoreSetup& s) {
        return vision::kNumVisionStates * (s.map.nodeCount() + sonar::kNearCodes);
      })
      .def_property_readonly("learn", [](const CoreSetup& s) { return s.setup.train.learn; })
      .def("to_yaml", [](const CoreSetup& s) { return learning::trainSetupToYaml(s.setup); });

  m.def("decision_holds", [](const learning::LearnConfig& c, const CoreSetup& s, int decision_state, int state, int periods) {
    const learning::StateSpace space(vision::kNumVisionStates, s.map.nodeCount() + sonar::kNearCodes);
    int v, so;
    space.split(decision_state, v, so);  // throws std::out_of_range -> IndexError
    space.split(state, v, so);
    if (periods < 0) throw std::invalid_argument("periods must not be negative");
    return learning::decisionHolds(c, space, decision_state, state, periods);
  }, py::arg("learn"), py::arg("config"), py::arg("decision_state"), py::arg("state"), py::arg("periods"),
  "Whether a decision taken in decision_state goes on after `periods` periods that ended in `state` (the trainer's rule).");

  py::class_<sim::Scenario>(m, "Scenario", "Robot pose, target and obstacle (the scenario file format, map frame).")
      .def(py::init(&makeScenario), py::arg("robot"), py::arg("target"), py::arg("obstacle") = py::none())
      .def_property_readonly("robot", [](const sim::Scenario& s) { return py::make_tuple(s.robot.x, s.robot.y, s.robot.theta); })
      .def_property_readonly("target", [](const sim::Scenario& s) { return py::make_tuple(s.target_x, s.target_y); })
      .def_property_readonly("obstacle", [](const sim::Scenario& s) { return scenarioDict(s)["obstacle"]; })
      .def("to_dict", &scenarioDict)
      .def("__eq__", [](const sim::Scenario& a, const sim::Scenario& b) { return a == b; })
      .def("__repr__", [](const sim::Scenario& s) { return "Scenario(" + py::repr(scenarioDict(s)).cast<std::string>() + ")"; });

  m.def("load_scenarios", [](const std::string& path, const CoreSetup& s) { return sim::loadScenarios(path, s.setup.sim); },
        py::arg("path"), py::arg("config"), "Every scenario of a scenario file, validated (ScenarioError names the bad one).");
  m.def("validate_scenario", [](const sim::Scenario& sc, const CoreSetup& s) { return sim::validateScenario(sc, s.setup.sim); },
        py::arg("scenario"), py::arg("config"), "'' when valid, else what is wrong.");

  py::class_<sim::ScenarioGenerator>(m, "ScenarioGenerator", "The trainer's seeded random scenarios.")
      .def(py::init([](const CoreSetup& s, uint64_t seed) { return sim::ScenarioGenerator(s.setup.sim, seed); }),
           py::arg("config"), py::arg("seed"))
      .def("next", &sim::ScenarioGenerator::next)
      .def("next_at_distance", [](sim::ScenarioGenerator& g, double d, double heading, double between) {
        if (!(d > 0)) throw std::invalid_argument("distance must be positive");
        return g.nextAtDistance(d, heading, between);
      }, py::arg("distance"), py::arg("max_heading_error"), py::arg("between_share"));

  m.def("trainer_scenario", [](const CoreSetup& s, uint64_t seed, uint64_t episode) {
    sim::ScenarioGenerator gen(s.setup.sim, streamSeed(seed, episode, kStreamScenario));
    return gen.next();
  }, py::arg("config"), py::arg("seed"), py::arg("episode"),
  "The full-task scenario the trainer draws for episode `episode` under `seed`.");

  py::class_<PyWorld>(m, "World", "The Box2D world: reset to a scenario, step with wheel levels, sensors.")
      .def(py::init([](const CoreSetup& s) { return std::make_unique<PyWorld>(s); }), py::arg("config"))
      .def("reset", &PyWorld::reset, py::arg("scenario"))
      .def("step", [](PyWorld& w, int left, int right) {
        const sim::WheelLevels l{left, right};
        if (!l.valid()) throw std::invalid_argument("wheel levels must be -1, 0 or 1");
        const sim::StepResult r = w.get().step(l);
        return py::make_tuple(std::string(sim::outcomeName(r.outcome)), r.touched_wall, r.touched_obstacle);
      }, py::arg("left"), py::arg("right"), "One control period; (outcome, touched_wall, touched_obstacle).")
      .def("sonar_ranges", [](PyWorld& w) { std::vector<double> r; w.get().sonarRanges(r); return r; })
      .def("render", [](PyWorld& w) { cv::Mat img; w.get().render(img); return toRgbArray(img); }, "The camera image (RGB).")
      .def("pose", [](PyWorld& w) { const auto p = w.get().robotPose(); return py::make_tuple(p.x, p.y, p.theta); },
           "The robot's pose in the map frame (for drawing only: no policy may see it).")
      .def("top_view", [](PyWorld& w, int size) {
        std::vector<sim::SonarReading> sonars;
        w.get().sonarExact(sonars);
        cv::Mat img;
        python::drawTopView(w.get().config(), w.get().scenario(), w.get().robotPose(), sonars, 0, img, size);
        return copyArray(img);
      }, py::arg("size") = 400)
      .def_property_readonly("steps", [](PyWorld& w) { return w.get().steps(); })
      .def_property_readonly("ready", &PyWorld::ready);

  py::class_<learning::Perception>(m, "Perception", "Render, track, quantize: what the nodes see.")
      .def(py::init([](const CoreSetup& s) {
        return std::make_unique<learning::Perception>(s.setup.tracker, sonar::SonarQuantizer(s.map, s.setup.quantizer));
      }), py::arg("config"))
      .def("reset", &learning::Perception::reset, "Start of an episode: forget where the target was last seen.")
      .def("observe", [](learning::Perception& p, PyWorld& w) {
        return observationDict(p.observe(w.get()), p.quantizer().config().first_sonar);
      }, py::arg("world"))
      .def("observe_image", [](learning::Perception& p, const py::array& image, const std::vector<double>& ranges,
                               const std::string& encoding) {
        const cv::Mat bgr = fromArray(image, encoding);
        return observationDict(p.observe(bgr, ranges), p.quantizer().config().first_sonar);
      }, py::arg("image"), py::arg("ranges"), py::arg("encoding") = "rgb8",
      "The same from a camera image and the 12 sonar ranges (the ROS path's inputs).")
      .def_property_readonly("states", [](const learning::Perception& p) { return p.space().size(); });

  py::class_<EnvCore>(m, "EnvCore", "One robot stepped per control period or per decision (gym.py).")
      .def(py::init([](const CoreSetup& s, bool decisions) { return std::make_unique<EnvCore>(s, decisions); }),
           py::arg("config"), py::arg("decisions") = false)
      .def("reset", &EnvCore::reset, py::arg("scenario"), py::arg("noise_seed"))
      .def("step", [](EnvCore& e, int action) {
        const python::EnvStep st = e.step(action);
        return py::make_tuple(st.reward, static_cast<int>(st.outcome), st.periods);
      }, py::arg("action"), "(reward, outcome code: -1 running, 0 success, 1 collision, 2 timeout, periods)")
      .def("raw", [](const EnvCore& e) {
        py::array_t<float> a(python::kRawSize);
        e.raw(a.mutable_data());
        return a;
      })
      .def("image", [](const EnvCore& e) { return toRgbArray(e.image()); })
      .def("top_view", [](const EnvCore& e, int size) {
        if (e.image().empty()) throw std::logic_error("no scenario yet: call reset() first");
        cv::Mat img;
        e.topView(img, size);
        return copyArray(img);
      }, py::arg("size") = 400)
      .def("observation", [](const EnvCore& e) {
        if (e.image().empty()) throw std::logic_error("no scenario yet: call reset() first");
        return observationDict(e.observation(), e.perception().quantizer().config().first_sonar);
      })
      .def("pose", [](const EnvCore& e) {
        if (e.image().empty()) throw std::logic_error("no scenario yet: call reset() first");
        const auto p = e.world().robotPose();
        return py::make_tuple(p.x, p.y, p.theta);
      }, "The robot's pose in the map frame (for drawing and tests only: no policy may see it).")
      .def_property_readonly("state", [](const EnvCore& e) { return e.observation().state; })
      .def_property_readonly("vision", [](const EnvCore& e) { return e.observation().vision; })
      .def_property_readonly("sonar", [](const EnvCore& e) { return e.observation().sonar; })
      .def_property_readonly("steps", &EnvCore::steps)
      .def_property_readonly("running", &EnvCore::running);

  m.def("run_episode", [](const CoreSetup& s, const sim::Scenario& scenario, std::vector<int> actions, bool decisions,
                          uint64_t noise_seed) {
    if (actions.empty()) throw std::invalid_argument("actions is empty");
    for (int a : actions) checkAction(a);
    learning::LearnConfig learn = s.setup.train.learn;
    if (!decisions) learn.repeat_until_change = false;  // every control period a decision
    sim::World world(s.setup.sim);
    learning::Perception perception(s.setup.tracker, sonar::SonarQuantizer(s.map, s.setup.quantizer));
    world.seedNoise(noise_seed);
    ScriptedController controller(std::move(actions), world);
    std::mt19937_64 rng(0);
    std::vector<learning::Transition> transitions;
    learning::EpisodeResult r;
    {
      py::gil_scoped_release release;
      r = learning::runEpisode(world, perception, scenario, controller, rng, learn,
                               [&](const learning::Transition& tr) { transitions.push_back(tr); });
    }
    py::dict d;
    d["outcome"] = sim::outcomeName(r.outcome);
    d["steps"] = r.steps;
    d["decisions"] = r.decisions;
    d["states"] = controller.states;
    d["poses"] = controller.poses;
    d["decision_steps"] = controller.steps;
    d["actions"] = controller.taken;
    std::vector<double> rewards;
    std::vector<int> periods, next_states;
    std::vector<bool> terminal;
    for (const auto& t : transitions) {
      rewards.push_back(t.reward);
      periods.push_back(t.periods);
      next_states.push_back(t.next_state);
      terminal.push_back(t.terminal);
    }
    d["rewards"] = rewards;
    d["periods"] = periods;
    d["next_states"] = next_states;
    d["terminal"] = terminal;
    return d;
  }, py::arg("config"), py::arg("scenario"), py::arg("actions"), py::arg("decisions"), py::arg("noise_seed") = 0,
  "learning::runEpisode with a scripted controller (action i at decision i, the last one after the list):\n"
  "the trainer's own loop, for comparing the environment with it.");

  m.def("bench_env_core", [](const CoreSetup& s, double seconds, uint64_t seed) {
    if (!(seconds > 0)) throw std::invalid_argument("seconds must be positive");
    long long steps = 0;
    double rate = 0;
    {
      py::gil_scoped_release release;
      rate = benchEnvCore(s, seconds, seed, steps);
    }
    return py::make_tuple(rate, steps);
  }, py::arg("config"), py::arg("seconds"), py::arg("seed") = 1,
  "Control periods per second of the environment's C++ step (EnvCore, raw observation) with uniform random\n"
  "allowed actions, and the periods run: the environment without Python.");

  m.def("bench_run_episode", [](const CoreSetup& s, double seconds, uint64_t seed, bool decisions) {
    if (!(seconds > 0)) throw std::invalid_argument("seconds must be positive");
    long long steps = 0;
    double rate = 0;
    {
      py::gil_scoped_release release;
      rate = benchRunEpisode(s, seconds, seed, decisions, steps);
    }
    return py::make_tuple(rate, steps);
  }, py::arg("config"), py::arg("seconds"), py::arg("seed") = 1, py::arg("decisions") = false,
  "Control periods per second of learning::runEpisode with a uniform random controller (the trainer's loop),\n"
  "and the periods run; decisions: the trainer's action repetition, else a decision every period.");
}
