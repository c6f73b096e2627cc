#include "config/config_registry.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <system_error>
#include <type_traits>
#include <utility>

#include "sim/limits.h"
#include "util/text.h"

namespace fwuav::config_internal {
namespace {

// ---------------------------------------------------------------------------------------
// Rules.

std::string FormatBound(double x) {
  if (x == std::floor(x) && std::fabs(x) < 1e15) {
    return std::to_string(static_cast<long long>(x));
  }
  return ShortestDouble(x);
}

double AsNumber(const Value& value) {
  if (const int* i = std::get_if<int>(&value)) return *i;
  if (const std::uint64_t* u = std::get_if<std::uint64_t>(&value)) return static_cast<double>(*u);
  if (const double* d = std::get_if<double>(&value)) return *d;
  return std::numeric_limits<double>::quiet_NaN();
}

// Any value of the key's type (finiteness of numbers is checked for every key anyway).
Rule Any() {
  return {[](const Value&) { return true; }, ""};
}

// Any finite number (the finiteness itself is checked for every numeric key).
Rule Finite() {
  return {[](const Value&) { return true; }, "finite"};
}

// x > lo.
Rule Above(double lo) {
  return {[lo](const Value& v) { return AsNumber(v) > lo; }, "> " + FormatBound(lo)};
}

// x >= lo.
Rule AtLeast(double lo) {
  return {[lo](const Value& v) { return AsNumber(v) >= lo; }, ">= " + FormatBound(lo)};
}

// lo <= x <= hi, either end open if asked.
Rule Between(double lo, double hi, bool lo_open = false, bool hi_open = false) {
  std::string text = std::string("in ") + (lo_open ? "(" : "[") + FormatBound(lo) + ", " +
                     FormatBound(hi) + (hi_open ? ")" : "]");
  return {[=](const Value& v) {
            const double x = AsNumber(v);
            return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
          },
          text};
}

// A non-empty list of at most `max_count` layer sizes, each in [1, max_width].
Rule LayerSizes(int max_count, int max_width) {
  return {[=](const Value& v) {
            const auto* sizes = std::get_if<std::vector<int>>(&v);
            if (sizes == nullptr || sizes->empty() ||
                sizes->size() > static_cast<std::size_t>(max_count)) {
              return false;
            }
            return std::all_of(sizes->begin(), sizes->end(),
                               [=](int n) { return n >= 1 && n <= max_width; });
          },
          "1 to " + std::to_string(max_count) + " sizes, each in [1, " + std::to_string(max_width) +
              "]"};
}

// A learner's name: "ddqn" or "ddqn-" followed by dash-separated words of [a-z0-9], at most 40
// characters, so that it can never be a heuristic's or an oracle's name.
Rule LearnerName() {
  return {[](const Value& v) {
            const auto* s = std::get_if<std::string>(&v);
            if (s == nullptr || s->size() > 40 || s->rfind("ddqn", 0) != 0) return false;
            char last = 'q';
            for (std::size_t i = 4; i < s->size(); ++i) {
              const char c = (*s)[i];
              const bool word = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
              if (!(word || (c == '-' && last != '-'))) return false;
              last = c;
            }
            return s->size() == 4 || ((*s)[4] == '-' && last != '-');
          },
          "ddqn or ddqn-WORD[-WORD...] with words of a-z, 0-9 (at most 40 characters)"};
}

// Fleet sizes (sweep.uavs): at least one, each in [1, kMaxUavs], distinct and ascending (as
// ParseFleetSpec and CheckFleetSizes leave them).
Rule FleetSizes() {
  return {[](const Value& v) {
            const auto* sizes = std::get_if<std::vector<int>>(&v);
            if (sizes == nullptr || sizes->empty()) return false;
            for (std::size_t i = 0; i < sizes->size(); ++i) {
              const int u = (*sizes)[i];
              if (u < 1 || u > kMaxUavs || (i > 0 && u <= (*sizes)[i - 1])) return false;
            }
            return true;
          },
          "distinct sizes in [1, " + std::to_string(kMaxUavs) + "], ascending"};
}

// A non-empty list of names, each non-empty, without commas or surrounding spaces (so that the
// comma list of --set and --learners reads it back).
Rule Names() {
  return {[](const Value& v) {
            const auto* names = std::get_if<std::vector<std::string>>(&v);
            if (names == nullptr || names->empty()) return false;
            return std::all_of(names->begin(), names->end(), [](const std::string& n) {
              return !n.empty() && n.find(',') == std::string::npos && Trim(n).size() == n.size();
            });
          },
          "a non-empty list of names without commas"};
}

// A named world (configs/worlds/NAME.toml), a world file FILE.toml, or "" (none).
Rule WorldName() {
  std::string text = "empty, one of";
  const std::vector<std::string> names = WorldNames();
  for (std::size_t i = 0; i < names.size(); ++i) text += (i == 0 ? " " : ", ") + names[i];
  return {[](const Value& v) {
            const auto* s = std::get_if<std::string>(&v);
            return s != nullptr && (s->empty() || IsWorld(*s));
          },
          text + " or a FILE.toml"};
}

// The rule of a learner hyperparameter's limits (nn/dqn_learner.h's table): its interval with
// the configuration's cap applied.
Rule RuleOf(const HyperparameterInterval& limits) {
  const double hi = std::min(limits.hi, limits.cap);
  if (std::isinf(hi)) return limits.lo_open ? Above(limits.lo) : AtLeast(limits.lo);
  return Between(limits.lo, hi, limits.lo_open, limits.hi_open && limits.hi <= limits.cap);
}
Rule RuleOf(const LayerSizeLimits& limits) {
  return LayerSizes(limits.max_layers, limits.max_width);
}
Rule RuleOf(AnyValue) { return Any(); }

// ---------------------------------------------------------------------------------------
// The registry builder: one Add() per parameter.

template <typename T, std::size_t I = 0>
constexpr ValueType TypeOf() {
  static_assert(I < std::variant_size_v<Value>, "unsupported configuration value type");
  if constexpr (std::is_same_v<std::variant_alternative_t<I, Value>, T>) {
    return static_cast<ValueType>(I);
  } else {
    return TypeOf<T, I + 1>();
  }
}

struct Registry {
  std::vector<SectionInfo> sections;
  std::vector<ConfigEntry> entries;
};

template <typename S>
class SectionBuilder {
 public:
  SectionBuilder(Registry& registry, std::string name, S Config::*section, std::string help)
      : registry_(registry), name_(std::move(name)), section_(section) {
    registry_.sections.push_back({name_, std::move(help)});
  }

  template <typename T>
  SectionBuilder& Add(std::string name, T S::*field, std::string help, Rule rule) {
    return Add(std::move(name), field, std::move(help), std::move(rule), TypeOf<T>());
  }

  // Fleet sizes: stored as a std::vector<int>, read from an array or a spec string (kFleet).
  SectionBuilder& AddFleet(std::string name, std::vector<int> S::*field, std::string help) {
    return Add(std::move(name), field, std::move(help), FleetSizes(), ValueType::kFleet);
  }

  template <typename T>
  SectionBuilder& Add(std::string name, T S::*field, std::string help, Rule rule, ValueType type) {
    S Config::*section = section_;
    ConfigEntry entry;
    entry.section = name_;
    entry.key = name_ + "." + name;
    entry.name = std::move(name);
    entry.type = type;
    entry.help = std::move(help);
    entry.rule = std::move(rule);
    entry.get = [section, field](const Config& c) {
      return Value(std::in_place_type<T>, (c.*section).*field);
    };
    entry.set = [section, field](Config& c, const Value& v) {
      (c.*section).*field = std::get<T>(v);
    };
    registry_.entries.push_back(std::move(entry));
    return *this;
  }

  // A row of nn/dqn_learner.h's hyperparameter table: a number, layer sizes or a bool with the
  // rule of its limits, or an enum with its names.
  template <typename T, typename Limits>
  SectionBuilder& AddRow(std::string name, T S::*field, std::string help, const Limits& limits) {
    return Add(std::move(name), field, std::move(help), RuleOf(limits));
  }
  template <typename E, std::size_t N>
  SectionBuilder& AddRow(std::string name, E S::*field, std::string help,
                         const std::pair<const char*, E> (&names)[N]) {
    return AddEnum(std::move(name), field, std::move(help),
                   std::vector<std::pair<std::string, E>>(std::begin(names), std::end(names)));
  }

  // An option whose values are names: stored as the enum E, read and written (TOML, --set,
  // config.json) as one of `names`, validated by name, never compared as a string at run time.
  // `aliases` are further accepted names (e.g. the bools of a former bool option; a TOML or
  // JSON bool reads as "true"/"false"), never written back.
  template <typename E>
  SectionBuilder& AddEnum(std::string name, E S::*field, std::string help,
                          std::vector<std::pair<std::string, E>> names,
                          std::vector<std::pair<std::string, E>> aliases = {}) {
    S Config::*section = section_;
    ConfigEntry entry;
    entry.section = name_;
    entry.key = name_ + "." + name;
    entry.name = std::move(name);
    entry.type = ValueType::kString;
    entry.check_when_set = true;
    entry.help = std::move(help);
    std::string text = "one of";
    for (const auto& [n, e] : names) {
      text += (n == names.front().first ? " " : ", ") + n;
      entry.choices.push_back(n);
    }
    std::vector<std::pair<std::string, E>> accepted = names;
    accepted.insert(accepted.end(), aliases.begin(), aliases.end());
    entry.rule = {[accepted](const Value& v) {
                    const std::string* s = std::get_if<std::string>(&v);
                    return s != nullptr &&
                           std::any_of(accepted.begin(), accepted.end(),
                                       [&](const auto& p) { return p.first == *s; });
                  },
                  text};
    entry.get = [section, field, names](const Config& c) {
      const E value = (c.*section).*field;
      for (const auto& [n, e] : names) {
        if (e == value) return Value(n);
      }
      return Value(std::string("?"));  // unreachable: every enumerator has a name
    };
    // Called only with a name the rule allows (config.cc's Assign checks check_when_set).
    entry.set = [section, field, accepted](Config& c, const Value& v) {
      for (const auto& [n, e] : accepted) {
        if (n == std::get<std::string>(v)) (c.*section).*field = e;
      }
    };
    registry_.entries.push_back(std::move(entry));
    return *this;
  }

 private:
  Registry& registry_;
  std::string name_;
  S Config::*section_;
};

// THE TABLE. Help lines: what the parameter is, its symbol in model.md, the unit in brackets.
Registry BuildRegistry() {
  Registry r;

  SectionBuilder<TrialParams>(r, "trial", &Config::trial,
                              "How a Monte-Carlo trial is drawn (model.md §1)")
      .Add("uav_density_per_km2", &TrialParams::uav_density_per_km2,
           "UAV density lambda_uav; area side L = sqrt(U / lambda_uav) [1/km^2]", Above(0))
      .Add("user_density_per_km2", &TrialParams::user_density_per_km2,
           "mean user density lambda_user (of the PPP, or of the Thomas process) [1/km^2]",
           Above(0))
      .Add("kmeans_max_iterations", &TrialParams::kmeans_max_iterations,
           "Lloyd iteration cap of the K-means center-points [-]", Between(1, 1'000'000))
      .Add("neighbours", &TrialParams::neighbours,
           "|U_i|: nearest center-points counted as neighbours of a UAV [-]", Between(0, 64))
      .Add("max_redraws", &TrialParams::max_redraws,
           "redraws allowed when a trial has fewer users than UAVs [-]", Between(0, 1'000'000))
      .AddEnum("users", &TrialParams::users,
               "user placement: ppp (the paper's, uniform) or thomas (hotspots: a Thomas cluster "
               "process of the same mean density) [-]",
               {{"ppp", UserModel::kPpp}, {"thomas", UserModel::kThomas}})
      .Add("cluster_density_per_km2", &TrialParams::cluster_density_per_km2,
           "lambda_parent: density of the hotspot centres, users = thomas only [1/km^2]",
           Between(0, 10'000, /*lo_open=*/true))
      .Add("cluster_sigma_m", &TrialParams::cluster_sigma_m,
           "sigma: spread of a hotspot, per axis, users = thomas only [m]",
           Between(0, 10'000, /*lo_open=*/true));

  SectionBuilder<FlightParams>(r, "flight", &Config::flight,
                               "Kinematics and episode timing (model.md §2)")
      .Add("timestep_s", &FlightParams::timestep_s, "tau: duration of one timestep [s]", Above(0))
      .Add("steps", &FlightParams::steps, "T: measured timesteps per episode [-]",
           Between(1, kMaxSteps))
      .Add("radius_min_m", &FlightParams::radius_min_m, "r_min: smallest orbit radius [m]",
           Above(0))
      .Add("radius_max_m", &FlightParams::radius_max_m, "r_max: largest orbit radius [m]", Above(0))
      .Add("height_min_m", &FlightParams::height_min_m, "h_min: lowest flight height [m]", Above(0))
      .Add("height_max_m", &FlightParams::height_max_m, "h_max: highest flight height [m]",
           Above(0))
      .Add("radius_step_m", &FlightParams::radius_step_m,
           "r_inc: radius change of actions 1 and 2 [m]", Above(0))
      .Add("height_step_m", &FlightParams::height_step_m,
           "h_inc: height change of actions 3 and 4 [m]", Above(0))
      .Add("initial_height_m", &FlightParams::initial_height_m,
           "height of every UAV at t = 1, within [h_min, h_max] [m]", Above(0));

  SectionBuilder<ChannelParams>(
      r, "channel", &Config::channel,
      "Radio channel: the paper's, all links line-of-sight (model.md §3), or a §11 model")
      .Add("tx_power_w", &ChannelParams::tx_power_w, "p: UAV transmit power [W]", Above(0))
      .Add("near_field_loss_db", &ChannelParams::near_field_loss_db,
           "c: near-field path loss, linear 10^(c/10), model = paper only [dB]", Finite())
      .Add("pathloss_exponent", &ChannelParams::pathloss_exponent,
           "alpha: path-loss exponent, model = paper only [-]", Above(0))
      .Add("noise_power_w", &ChannelParams::noise_power_w, "sigma^2: noise power [W]", Above(0))
      .Add("bandwidth_hz", &ChannelParams::bandwidth_hz, "B: per-user bandwidth [Hz]", Above(0))
      .Add("beamwidth_deg", &ChannelParams::beamwidth_deg,
           "eta: full half-power beamwidth of the UAV antenna [deg]",
           Between(0, 180, /*lo_open=*/true, /*hi_open=*/true))
      .Add("gain_slope_db", &ChannelParams::gain_slope_db,
           "12 in mu_dB = -min(floor, 12 (theta/eta)^2) [dB]", AtLeast(0))
      .Add("gain_floor_db", &ChannelParams::gain_floor_db,
           "largest attenuation of the antenna pattern [dB]", AtLeast(0))
      .AddEnum("model", &ChannelParams::model,
               "path-loss law (model.md §11): paper (§3, every link line-of-sight), al-hourani "
               "(Al-Hourani et al. 2014, with environment), 3gpp-uma-av or 3gpp-umi-av (TR "
               "36.777 by reciprocity, a stress test) [-]",
               {{"paper", ChannelModel::kPaper},
                {"al-hourani", ChannelModel::kAlHourani},
                {"3gpp-uma-av", ChannelModel::kUmaAv},
                {"3gpp-umi-av", ChannelModel::kUmiAv}})
      .AddEnum("environment", &ChannelParams::environment,
               "the Al-Hourani fit (a, b, eta_LoS, eta_NLoS at 2 GHz), model = al-hourani only [-]",
               {{"suburban", AlHouraniEnvironment::kSuburban},
                {"urban", AlHouraniEnvironment::kUrban},
                {"dense-urban", AlHouraniEnvironment::kDenseUrban},
                {"highrise-urban", AlHouraniEnvironment::kHighriseUrban}})
      .AddEnum("antenna", &ChannelParams::antenna,
               "UAV antenna: cone (the down-tilted pattern of §3 eq. 1) or isotropic (mu = 1); "
               "beamwidth_deg, gain_slope_db and gain_floor_db shape the cone only [-]",
               {{"cone", AntennaPattern::kCone}, {"isotropic", AntennaPattern::kIsotropic}})
      .Add("carrier_ghz", &ChannelParams::carrier_ghz,
           "f_c of the §11 models' path loss (never the paper's c); TR 38.901's range, which "
           "TR 36.777 inherits; not with model = paper [GHz]",
           Between(0.5, 100))
      .AddEnum("los", &ChannelParams::los,
               "LoS/NLoS of the §11 models: db-mean (P PL_LoS + (1 - P) PL_NLoS in dB), "
               "power-mean (the mean received power) or sampled (a LoS state and, 3GPP, "
               "shadowing drawn per link and UAV cell); not with model = paper [-]",
               {{"db-mean", LosMode::kDbMean},
                {"power-mean", LosMode::kPowerMean},
                {"sampled", LosMode::kSampled}})
      .Add("decorrelation_m", &ChannelParams::decorrelation_m,
           "los = sampled only: horizontal side of the cell of the UAV's position on which a "
           "link's draws are keyed (the height side is 10 m) [m]",
           Between(1, 10000));

  SectionBuilder<FixedWingParams>(r, "fixed_wing", &Config::fixed_wing,
                                  "Fixed-wing propulsion energy, Zeng & Zhang 2017 (model.md §4)")
      .Add("c1", &FixedWingParams::c1, "aerodynamic parameter c1 [kg/m]", Above(0))
      .Add("c2", &FixedWingParams::c2, "aerodynamic parameter c2 [kg m^3/s^4]", Above(0))
      .Add("gravity_mps2", &FixedWingParams::gravity_mps2, "g: gravitational acceleration [m/s^2]",
           Above(0));

  SectionBuilder<HoverParams>(r, "hover", &Config::hover,
                              "Hovering quadcopter baseline, momentum theory (model.md §4)")
      .Add("mass_kg", &HoverParams::mass_kg, "m: take-off mass [kg]", Above(0))
      .Add("rotors", &HoverParams::rotors, "n_p: number of rotors [-]", Between(1, 64))
      .Add("rotor_radius_m", &HoverParams::rotor_radius_m, "r_p: rotor radius [m]", Above(0))
      .Add("air_density_kgpm3", &HoverParams::air_density_kgpm3, "rho: air density [kg/m^3]",
           Above(0))
      .Add("gravity_mps2", &HoverParams::gravity_mps2, "g: gravitational acceleration [m/s^2]",
           Above(0));

  SectionBuilder<MobilityParams>(r, "mobility", &Config::mobility,
                                 "Ground-user mobility (beyond the paper: static users)")
      .AddEnum(
          "model", &MobilityParams::model, "static or random-waypoint [-]",
          {{"static", MobilityModel::kStatic}, {"random-waypoint", MobilityModel::kRandomWaypoint}})
      .Add("speed_min_mps", &MobilityParams::speed_min_mps, "slowest user speed [m/s]", AtLeast(0))
      .Add("speed_max_mps", &MobilityParams::speed_max_mps, "fastest user speed [m/s]",
           Between(0, 1000))
      .Add("pause_s", &MobilityParams::pause_s, "pause at each waypoint [s]", AtLeast(0));

  SectionBuilder<OracleParams>(
      r, "oracle", &Config::oracle,
      "Search of the oracles' static orbits (beyond the paper; model.md §6)")
      .Add("rounds", &OracleParams::rounds,
           "cap on the passes of coordinate ascent over the UAVs; a start stops earlier when no "
           "UAV moves [-]",
           Between(1, 1000))
      .Add("restarts", &OracleParams::restarts,
           "seeded random starts beside the min-radius and energy-saving ones [-]",
           Between(0, 1000))
      .AddEnum("refine", &OracleParams::refine,
               "refinement of a UAV's best coarse point on the r_inc/h_inc grid: window (every "
               "point within one coarse step) or climb (the window, then steps to the best of the "
               "8 neighbours while one improves) [-]",
               {{"window", OracleRefine::kWindow}, {"climb", OracleRefine::kClimb}});

  // The rows of the learning core's hyperparameters come from nn/dqn_learner.h's table.
#define FWUAV_DDQN_ROW(key, field, limits, help) .AddRow(#key, &DdqnParams::key, help, limits)
  SectionBuilder<DdqnParams>(r, "ddqn", &Config::ddqn,
                             "Multi-agent Dueling Double DQN (model.md §7)")
      .Add("name", &DdqnParams::name,
           "the learner's name: its strategy name in every output and its checkpoint's "
           "(ddqn: the paper's; configs/improved.toml names its ddqn-improved) [-]",
           LearnerName()) FWUAV_NETWORK_HYPERPARAMETERS(FWUAV_DDQN_ROW)
      .Add("state_stack", &DdqnParams::state_stack,
           "state vectors stacked into one network input [-]", Between(1, 64))
      .AddEnum("communication", &DdqnParams::communication,
               "neighbour actions in the state: chosen (already chosen this timestep), none "
               "(-1), previous (last timestep's); true/false mean chosen/none [-]",
               {{"chosen", Communication::kChosen},
                {"none", Communication::kNone},
                {"previous", Communication::kPrevious}},
               {{"true", Communication::kChosen}, {"false", Communication::kNone}})
      .AddEnum("decision_order", &DdqnParams::decision_order,
               "order the agents decide in each timestep: random permutation or fixed [-]",
               {{"random", DecisionOrder::kRandom}, {"fixed", DecisionOrder::kFixed}})
      .Add("shared_parameters", &DdqnParams::shared_parameters,
           "one network shared by all agents [-]", Any())
      .AddEnum("reward", &DdqnParams::reward,
               "agent reward: local-change (the paper's (EEloc^{t+1} - EEloc^t) / EEloc^1), "
               "difference (EEloc^{t+1} minus EEloc^{t+1} had the agent kept its orbit, / "
               "EEloc^1) or team (the fleet's (EE^{t+1} - EE^t) / EE^1, the same for every "
               "agent) [-]",
               {{"local-change", Reward::kLocalChange},
                {"difference", Reward::kDifference},
                {"team", Reward::kTeam}})
      .AddEnum("shared_updates", &DdqnParams::shared_updates,
               "gradient steps per timestep of the shared network: one, or per-agent (U steps, "
               "U x replay_capacity and warmup_transitions) [-]",
               {{"one", SharedUpdates::kOne}, {"per-agent", SharedUpdates::kPerAgent}})
      .Add("action_repeat", &DdqnParams::action_repeat,
           "k: decide every k timesteps, hold the action; rewards summed undiscounted [timesteps]",
           Between(1, kMaxSteps)) FWUAV_LEARNER_HYPERPARAMETERS(FWUAV_DDQN_ROW)
      .Add("n_step", &DdqnParams::n_step,
           "n-step returns over n decisions, bootstrap gamma^n, last n-1 dropped [decisions]",
           Between(1, kMaxSteps))
      .Add("epsilon_start", &DdqnParams::epsilon_start, "exploration rate at the start [-]",
           Between(0, 1))
      .Add("epsilon_decay", &DdqnParams::epsilon_decay,
           "factor applied to epsilon after every timestep [-]", Between(0, 1, /*lo_open=*/true))
      .Add("epsilon_min", &DdqnParams::epsilon_min, "floor of the exploration rate [-]",
           Between(0, 1))
      .AddEnum("action_encoding", &DdqnParams::action_encoding,
               "actions in the state (own previous, neighbours'): scalar (a/4, -1 for none; 16 "
               "features per state) or one-hot (5 features each, all 0 for none; 44) [-]",
               {{"scalar", ActionEncoding::kScalar}, {"one-hot", ActionEncoding::kOneHot}});
#undef FWUAV_DDQN_ROW

  // Each key is also an option of `fwuav sweep` (named in brackets), which overrides it.
  SectionBuilder<SweepParams>(r, "sweep", &Config::sweep,
                              "The fleet sweep (model.md §8), read by fwuav sweep only (train, "
                              "simulate and evaluate skip this table)")
      .AddFleet("uavs", &SweepParams::uavs,
                "fleet sizes U: an array, or a spec START:STOP[:STEP] (STOP included) or 2,4,6 "
                "(--uavs) [UAVs]")
      .Add("train_episodes", &SweepParams::train_episodes,
           "training episodes per fleet size and seed (--train-episodes) [episodes]",
           Between(1, kMaxEpisodes))
      .Add("eval_episodes", &SweepParams::eval_episodes,
           "fresh evaluation trials per fleet size and seed (--eval-episodes) [episodes]",
           Between(1, kMaxEpisodes))
      .Add("seeds", &SweepParams::seeds,
           "training seeds K per fleet size; the CIs then cover training randomness, folders "
           "uNN/seedK (--seeds) [-]",
           Between(1, kMaxSweepSeeds))
      .Add("seed", &SweepParams::seed,
           "sweep seed S: seed k of a fleet size trains with S for k = 0, DeriveSeed(S, sweep, k) "
           "otherwise (--seed) [-]",
           Rule{[](const Value&) { return true; }, "in [0, 2^64 - 1]"})
      .Add("log_steps_uavs", &SweepParams::log_steps_uavs,
           "also write steps.csv (Fig. 2) for this fleet size's evaluation; 0: none "
           "(--log-steps-uavs) [UAVs]",
           Between(0, kMaxUavs))
      .Add("log_steps_episodes", &SweepParams::log_steps_episodes,
           "evaluation episodes logged in steps.csv (--log-steps-episodes) [episodes]",
           Between(0, kMaxEpisodes))
      .Add("oracle_trials", &SweepParams::oracle_trials,
           "also evaluate the oracle (slow) on the first K evaluation trials of each job; 0: none "
           "(--oracle-trials) [trials]",
           Between(0, kMaxEpisodes))
      .Add("learners", &SweepParams::learners,
           "learners trained and evaluated at every fleet size: ddqn (this configuration's), a "
           "preset name or a TOML file whose [ddqn] table is laid over it; the first also "
           "evaluates the heuristics, the others go to uNN/NAME/ (--learners) [-]",
           Names())
      .Add("world", &SweepParams::world,
           "named world configs/worlds/NAME.toml laid over the configuration's [channel] and "
           "[trial] tables (--world); empty: none [-]",
           WorldName());

  return r;
}

const Registry& TheRegistry() {
  static const Registry registry = BuildRegistry();
  return registry;
}

// ---------------------------------------------------------------------------------------
// Suggestions.

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The candidate closest to `word` if it is close enough to be an obvious typo.
std::string Closest(std::string_view word, const std::vector<std::string>& candidates,
                    const std::function<std::size_t(const std::string&)>& distance) {
  const std::size_t threshold = std::max<std::size_t>(2, word.size() / 4);
  std::size_t best = threshold + 1;
  std::string best_candidate;
  for (const std::string& c : candidates) {
    const std::size_t d = distance(c);
    if (d < best) {
      best = d;
      best_candidate = c;
    }
  }
  return best_candidate.empty() ? "" : " (did you mean '" + best_candidate + "'?)";
}

}  // namespace

const std::vector<ConfigEntry>& Entries() { return TheRegistry().entries; }

const std::vector<SectionInfo>& Sections() { return TheRegistry().sections; }

const ConfigEntry* FindEntry(std::string_view key) {
  for (const ConfigEntry& entry : Entries()) {
    if (entry.key == key) return &entry;
  }
  return nullptr;
}

bool IsSection(std::string_view name) {
  return std::any_of(Sections().begin(), Sections().end(),
                     [name](const SectionInfo& s) { return s.name == name; });
}

std::string SuggestKey(std::string_view key) {
  const std::size_t dot = key.rfind('.');
  const std::string_view leaf = dot == std::string_view::npos ? key : key.substr(dot + 1);
  std::vector<std::string> keys;
  for (const ConfigEntry& entry : Entries()) keys.push_back(entry.key);
  return Closest(key, keys, [&](const std::string& candidate) {
    const ConfigEntry* entry = FindEntry(candidate);
    // The right name in the wrong (or no) section counts as one edit.
    if (entry->name == leaf) return std::size_t{1};
    return EditDistance(key, candidate);
  });
}

std::string SuggestSection(std::string_view name) {
  std::vector<std::string> names;
  for (const SectionInfo& s : Sections()) names.push_back(s.name);
  return Closest(name, names, [&](const std::string& c) { return EditDistance(name, c); });
}

std::string SuggestChoice(const ConfigEntry& entry, std::string_view value) {
  return Closest(value, entry.choices,
                 [&](const std::string& c) { return EditDistance(value, c); });
}

}  // namespace fwuav::config_internal
