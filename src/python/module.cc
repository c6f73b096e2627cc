// The pybind11 extension fwuav._core: sessions, vectorised sessions, configurations and
// checkpoint policies over the C++ core. Input is validated here or in the C++ classes (which
// throw InputError (a std::invalid_argument) -> ValueError, std::logic_error -> RuntimeError);
// every array handed to Python is a fresh copy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "agents/ddqn_policy.h"
#include "config/config.h"
#include "experiments/output.h"
#include "experiments/sweep_results.h"
#include "experiments/train.h"
#include "python/layout.h"
#include "python/session.h"
#include "python/vector_session.h"
#include "sim/limits.h"
#include "sim/scenario.h"
#include "util/errors.h"
#include "util/machine.h"

namespace py = pybind11;

namespace fwuav {
namespace {

Communication CommunicationByName(const std::string& name) {
  if (name == "chosen") return Communication::kChosen;
  if (name == "none") return Communication::kNone;
  if (name == "previous") return Communication::kPrevious;
  throw InputError("communication = '" + name + "': expected one of chosen, none, previous");
}

Config LoadPyConfig(const std::optional<std::string>& path,
                    const std::optional<std::string>& preset,
                    const std::vector<std::string>& overrides,
                    const std::optional<std::string>& world) {
  // As the CLI's --world: laid over the file or preset, before the overrides ("" none).
  const std::string w = world.value_or("");
  if (path && preset) {
    throw InputError("config and preset: give one of them, not both");
  }
  if (preset) {
    const std::optional<std::string_view> text = PresetText(*preset);
    if (!text) {
      std::string names;
      for (const std::string& n : PresetNames()) names += (names.empty() ? "" : ", ") + n;
      throw InputError("preset = '" + *preset + "': expected one of " + names);
    }
    return LoadConfigText(*text, "configs/" + *preset + ".toml", overrides, {"sweep"}, w);
  }
  return LoadConfig(path, overrides, {"sweep"}, w);
}

template <typename T>
py::array_t<T> NewArray(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape);
}

template <typename T>
std::span<T> Span(py::array_t<T>& a) {
  return {a.mutable_data(), static_cast<std::size_t>(a.size())};
}

// Checks an int32 C-contiguous array's shape (the Python layer has converted and range-checked
// it; this is the last line of defence).
void RequireShape(const py::array_t<int, py::array::c_style>& a, std::vector<py::ssize_t> shape,
                  const char* what) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t k = 0; ok && k < shape.size(); ++k) ok = a.shape(k) == shape[k];
  if (!ok) throw InputError(std::string(what) + ": wrong shape");
}

// A greedy fleet from a checkpoint, acting on stacked observations.
class CheckpointPolicy {
 public:
  explicit CheckpointPolicy(const std::string& path) {
    try {
      checkpoint_ = LoadCheckpoint(path);
    } catch (const FormatError& e) {
      throw InputError(e.what());
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  int uavs() const { return checkpoint_.uavs; }
  int observation_size() const {
    return checkpoint_.config.ddqn.state_stack *
           StateFeatures(checkpoint_.config.ddqn.action_encoding);
  }
  const Config& config() const { return checkpoint_.config; }
  int episodes_done() const { return checkpoint_.episodes_done; }
  std::uint64_t seed() const { return checkpoint_.seed; }
  int ActOne(int uav, const py::array_t<float, py::array::c_style | py::array::forcecast>& obs) {
    if (uav < 0 || uav >= uavs()) {
      throw InputError("uav index " + std::to_string(uav) + ": the fleet has " +
                       std::to_string(uavs()) + " UAVs");
    }
    if (obs.ndim() != 1 || obs.shape(0) != observation_size()) {
      throw InputError("observation of uav_" + std::to_string(uav) + ": expected shape (" +
                       std::to_string(observation_size()) + ",)");
    }
    return checkpoint_.fleet->learner(uav).GreedyAction(obs.data());
  }

 private:
  Checkpoint checkpoint_;
};

}  // namespace
}  // namespace fwuav

PYBIND11_MODULE(_core, m) {
  using namespace fwuav;
  m.doc() = "fwuav's C++ core (use the fwuav package, not this module)";
  m.attr("__version__") = FwuavVersion();
  // The layouts of python/layout.h (functions, so that their stubs carry the element types).
  m.attr("NUM_ACTIONS") = kNumActions;
  // sim/limits.h's caps, for the Python package's own argument checks.
  m.attr("MAX_UAVS") = kMaxUavs;
  m.attr("MAX_STEPS") = kMaxSteps;
  m.attr("MAX_EPISODES") = kMaxEpisodes;
  // The CSV headers the CLI writes; fwuav.csvio declares them for the pure-Python modules, and
  // tests/python/test_package.py checks the two against each other.
  m.def(
      "csv_headers",
      [] {
        return std::map<std::string, std::string>{{"episodes", kEpisodesHeader},
                                                  {"steps", kStepsHeader},
                                                  {"training", kTrainingHeader},
                                                  {"sweep", kSweepHeader}};
      },
      "The headers of episodes.csv, steps.csv, training.csv and sweep.csv, as the CLI writes them");
  m.attr("STATE_FEATURES") = kScalarStateFeatures;  // per state, ddqn.action_encoding = scalar
  m.attr("STATE_NEIGHBOURS") = kStateNeighbours;
  m.def(
      "action_names",
      [] { return std::vector<std::string>(std::begin(kActionNames), std::end(kActionNames)); },
      "The actions by index (model.md §2)");
  m.def(
      "action_range", [] { return ActionRangeText(); },
      "The action range as error messages write it (\"0..4\")");
  m.def(
      "measurement_names",
      [] {
        return std::vector<std::string>(std::begin(kMeasurementNames), std::end(kMeasurementNames));
      },
      "The fields of Session.measurement(), in order (the steps.csv names)");
  m.def("state_names", &StateNames, py::arg("uavs"),
        "The names of Session.state()'s entries: uav_<i>.<feature> per UAV, then t");

  py::class_<Config>(m, "Config", "A validated run configuration (as `fwuav config` prints it)")
      .def("to_json", [](const Config& c) { return ConfigToJson(c).dump(); })
      .def("to_toml", [](const Config& c) { return ConfigToToml(c); })
      .def("get", [](const Config& c, const std::string& key) { return GetConfigValue(c, key); })
      .def(
          "with_overrides",
          [](const Config& c, const std::vector<std::string>& o,
             const std::optional<std::string>& world) {
            Config copy = c;
            if (world && !world->empty()) ApplyWorld(copy, *world, "world");
            return ApplyOverrides(std::move(copy), o);
          },
          py::arg("overrides"), py::arg("world") = py::none(),
          "A copy with the named world (configs/worlds/NAME.toml or a FILE.toml) laid over it, "
          "then `key=value` overrides applied, validated")
      .def_property_readonly("steps", [](const Config& c) { return c.flight.steps; })
      .def(py::pickle(
          [](const Config& c) { return ConfigToJson(c).dump(); },
          [](const std::string& s) { return ConfigFromJson(nlohmann::json::parse(s)); }));
  m.def(
      "observation_layout",
      [](const Config& c) {
        const std::vector<ObservationEntry> layout =
            ObservationLayout(c.ddqn.action_encoding, c.ddqn.state_stack);
        std::vector<std::string> names;
        auto low = NewArray<float>({static_cast<py::ssize_t>(layout.size())});
        auto high = NewArray<float>({static_cast<py::ssize_t>(layout.size())});
        for (std::size_t k = 0; k < layout.size(); ++k) {
          names.push_back(layout[k].name);
          low.mutable_data()[k] = layout[k].low;
          high.mutable_data()[k] = layout[k].high;
        }
        return std::make_tuple(names, low, high);
      },
      py::arg("config"),
      "(names, low, high) of the stacked observation under the configuration's "
      "ddqn.action_encoding and ddqn.state_stack (python/layout.h)");
  m.def("config_from_json",
        [](const std::string& s) { return ConfigFromJson(nlohmann::json::parse(s), "config"); });
  m.def("load_config", &LoadPyConfig, py::arg("path"), py::arg("preset"), py::arg("overrides"),
        py::arg("world") = py::none());
  m.def(
      "cpu_model",
      [](const std::optional<std::string>& cpuinfo_text) {
        if (!cpuinfo_text) return CpuModel();
        std::istringstream in(*cpuinfo_text);
        return CpuModelFrom(in);
      },
      py::arg("cpuinfo_text") = py::none(),
      "The CPU model as config.json records it (util/machine.h's CpuModel): this machine's, or "
      "that of the given /proc/cpuinfo text");
  m.def("preset_names", &PresetNames);
  m.def("world_names", &WorldNames);
  m.def("config_keys", &ConfigKeys);
  m.def("strategies", &SessionStrategies);

  py::class_<Trial>(m, "Trial", "A trial (scenario) the envs fly in every episode")
      .def_property_readonly("uavs", &Trial::uavs)
      .def_property_readonly("users", &Trial::users);
  m.def(
      "load_scenario",
      [](const std::string& path, const Config& c) {
        return LoadScenario(path, c.flight, c.trial);
      },
      py::arg("path"), py::arg("config"));

  py::class_<Session>(m, "Session")
      .def(py::init([](const Config& c, int uavs, const std::optional<Trial>& scenario,
                       const std::string& communication) {
             return std::make_unique<Session>(c, uavs, scenario,
                                              CommunicationByName(communication));
           }),
           py::arg("config"), py::arg("uavs"), py::arg("scenario"), py::arg("communication"))
      .def("reset", &Session::Reset, py::arg("seed"), py::arg("episode"), py::arg("strategy"))
      .def_property_readonly("uavs", &Session::uavs)
      .def_property_readonly("observation_size", &Session::observation_size)
      .def_property_readonly("state_size", &Session::state_size)
      .def_property_readonly("t", &Session::t)
      .def_property_readonly("steps", &Session::steps)
      .def_property_readonly("done", &Session::done)
      .def_property_readonly("seed", &Session::seed)
      .def_property_readonly("episode", &Session::episode)
      .def_property_readonly("current_agent", &Session::current_agent)
      .def("order",
           [](const Session& s) {
             auto a = NewArray<int>({s.uavs()});
             std::copy(s.order().begin(), s.order().end(), a.mutable_data());
             return a;
           })
      .def("decide", &Session::Decide, py::arg("action"))
      .def(
          "step",
          [](Session& s, const py::array_t<int, py::array::c_style>& actions) {
            RequireShape(actions, {s.uavs()}, "actions");
            s.Step({actions.data(), static_cast<std::size_t>(s.uavs())});
          },
          py::arg("actions"))
      .def("observe_all",
           [](Session& s) {
             auto a = NewArray<float>({s.uavs(), s.observation_size()});
             s.ObserveAll(Span(a));
             return a;
           })
      .def(
          "peek",
          [](Session& s, int uav) {
            auto a = NewArray<float>({s.observation_size()});
            s.Peek(uav, Span(a));
            return a;
          },
          py::arg("uav"))
      .def("rewards",
           [](const Session& s) {
             auto a = NewArray<double>({s.uavs()});
             std::copy(s.rewards().begin(), s.rewards().end(), a.mutable_data());
             return a;
           })
      .def("measurement",
           [](const Session& s) {
             auto a = NewArray<double>({kMeasurementFields, s.uavs()});
             s.Measurement(Span(a));
             return a;
           })
      .def("state",
           [](const Session& s) {
             auto a = NewArray<float>({s.state_size()});
             s.State(Span(a));
             return a;
           })
      .def(
          "policy_actions",
          [](Session& s, const std::string& name) {
            auto a = NewArray<int>({s.uavs()});
            s.PolicyActions(name, Span(a));
            return a;
          },
          py::arg("name"))
      .def("world", [](const Session& s) {
        // Positions for rendering: a dict of fresh numpy arrays and numbers.
        const Environment& e = s.env();
        auto copy = [](std::span<const double> v) -> py::object {
          auto a = NewArray<double>({static_cast<py::ssize_t>(v.size())});
          std::copy(v.begin(), v.end(), a.mutable_data());
          return a;
        };
        std::map<std::string, py::object> d;
        d["user_x_m"] = copy(e.user_x_m());
        d["user_y_m"] = copy(e.user_y_m());
        d["center_x_m"] = copy(e.trial().center_x_m);
        d["center_y_m"] = copy(e.trial().center_y_m);
        d["x_m"] = copy(e.x_m());
        d["y_m"] = copy(e.y_m());
        d["radius_m"] = copy(e.radius_m());
        d["height_m"] = copy(e.height_m());
        d["area_m"] = py::float_(e.trial().area_m);
        d["t"] = py::int_(e.t());
        d["steps"] = py::int_(e.steps());
        d["total_throughput_bits"] = py::float_(e.total_throughput_bits());
        d["total_energy_j"] = py::float_(e.total_energy_j());
        return d;
      });

  py::class_<VectorSession>(m, "VectorSession")
      .def(py::init<const Config&, int, const std::optional<Trial>&, int, int>(), py::arg("config"),
           py::arg("uavs"), py::arg("scenario"), py::arg("num_envs"), py::arg("threads"))
      .def_property_readonly("num_envs", &VectorSession::num_envs)
      .def_property_readonly("uavs", &VectorSession::uavs)
      .def_property_readonly("observation_size", &VectorSession::observation_size)
      .def_property_readonly("state_size", &VectorSession::state_size)
      .def_property_readonly("steps", &VectorSession::steps)
      .def_property_readonly("threads", &VectorSession::threads)
      .def_property_readonly("started", &VectorSession::started)
      .def_property_readonly("seed", &VectorSession::seed)
      .def_property_readonly("strategy", &VectorSession::strategy)
      .def("episodes",
           [](const VectorSession& v) {
             const std::vector<int> e = v.episodes();
             auto a = NewArray<std::int64_t>({v.num_envs()});
             std::copy(e.begin(), e.end(), a.mutable_data());
             return a;
           })
      .def("next_episodes",
           [](const VectorSession& v) {
             auto a = NewArray<std::int64_t>({v.num_envs()});
             std::copy(v.next_episodes().begin(), v.next_episodes().end(), a.mutable_data());
             return a;
           })
      .def(
          "reset",
          [](VectorSession& v, std::uint64_t seed, const std::vector<std::int64_t>& episodes,
             const std::string& strategy) {
            auto obs = NewArray<float>({v.num_envs(), v.uavs(), v.observation_size()});
            std::span<float> o = Span(obs);
            {
              py::gil_scoped_release release;
              v.Reset(seed, episodes, strategy, o);
            }
            return obs;
          },
          py::arg("seed"), py::arg("episodes"), py::arg("strategy"))
      .def(
          "step",
          [](VectorSession& v, const py::array_t<int, py::array::c_style>& actions) {
            const py::ssize_t n = v.num_envs(), u = v.uavs(), d = v.observation_size();
            RequireShape(actions, {n, u}, "actions");
            auto obs = NewArray<float>({n, u, d});
            auto final_obs = NewArray<float>({n, u, d});
            auto rewards = NewArray<double>({n, u});
            auto measurement = NewArray<double>({kMeasurementFields, n, u});
            auto t = NewArray<int>({n});
            auto truncated = NewArray<bool>({n});
            VectorSession::StepOutput out{
                Span(obs),
                Span(rewards),
                {reinterpret_cast<std::uint8_t*>(truncated.mutable_data()),
                 static_cast<std::size_t>(n)},
                Span(final_obs),
                Span(measurement),
                Span(t)};
            std::span<const int> a(actions.data(), static_cast<std::size_t>(n * u));
            {
              py::gil_scoped_release release;
              v.Step(a, out);
            }
            return std::make_tuple(obs, rewards, truncated, final_obs, measurement, t);
          },
          py::arg("actions"),
          "(obs, rewards, truncated, final_obs, measurement [fields, N, U], t [N]) of the step")
      .def(
          "measurement",
          [](const VectorSession& v) {
            auto measurement = NewArray<double>({kMeasurementFields, v.num_envs(), v.uavs()});
            auto t = NewArray<int>({v.num_envs()});
            v.Measurement(Span(measurement), Span(t));
            return std::make_tuple(measurement, t);
          },
          "(measurement [fields, N, U], t [N]) of every env now")
      .def("state",
           [](const VectorSession& v) {
             auto a = NewArray<float>({v.num_envs(), v.state_size()});
             v.State(Span(a));
             return a;
           })
      .def(
          "policy_actions",
          [](VectorSession& v, const std::string& name) {
            auto a = NewArray<int>({v.num_envs(), v.uavs()});
            std::span<int> out = Span(a);
            {
              py::gil_scoped_release release;
              v.PolicyActions(name, out);
            }
            return a;
          },
          py::arg("name"));

  py::class_<CheckpointPolicy>(m, "CheckpointPolicy")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("uavs", &CheckpointPolicy::uavs)
      .def_property_readonly("observation_size", &CheckpointPolicy::observation_size)
      .def_property_readonly("config", &CheckpointPolicy::config)
      .def_property_readonly("episodes_done", &CheckpointPolicy::episodes_done)
      .def_property_readonly("seed", &CheckpointPolicy::seed)
      .def("act_one", &CheckpointPolicy::ActOne, py::arg("uav"), py::arg("obs"));
}
