#include "config/config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include "agents/action_encoding.h"
#include "config/config_registry.h"
#include "config/config_support.h"
#include "util/files.h"
#include "util/text.h"

#if !TOML_EXCEPTIONS
#error "src/config expects toml++ to report parse errors by exception"
#endif

namespace fwuav {
namespace {

using config_internal::Assign;
using config_internal::ConfigEntry;
using config_internal::Entries;
using config_internal::EntryOrFail;
using config_internal::Fail;
using config_internal::FailUnknownSection;
using config_internal::FindEntry;
using config_internal::FormatTomlValue;
using config_internal::FormatValue;
using config_internal::NarrowToInt;
using config_internal::Quoted;
using config_internal::Sections;
using config_internal::Show;
using config_internal::Value;
using config_internal::ValueType;

// Caps on the estimated replay memory and on the users a trial may expect (ValidateConfig).
constexpr double kMaxReplayValues = 1e8;  // capacity x stack x features, per agent
constexpr double kMaxUsersPerUav = 1e5;   // lambda_user / lambda_uav

// "path:line:col: " of a TOML node or key.
std::string Where(const toml::source_region& source) {
  std::string where = source.path ? OneLine(std::string(*source.path)) : std::string("<toml>");
  if (source.begin) {
    where += ":" + std::to_string(source.begin.line) + ":" + std::to_string(source.begin.column);
  }
  return where + ": ";
}

// A TOML value on one line, as written in the file.
std::string TomlText(const toml::node& node) {
  if (node.is_table()) return "a table";
  std::ostringstream out;
  node.visit([&out](const auto& n) { out << n; });
  std::string text = out.str();
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

// ---------------------------------------------------------------------------------------
// Values out of TOML documents: nullopt with `problem` set on a type mismatch, and `shown` (the
// value as the message names it, TomlText) quoted where a fleet spec or list was read but refused,
// as the sweep's messages have always put it ("sweep.uavs = '4:2': STOP 2 is below START 4").

std::optional<Value> FromToml(ValueType type, const toml::node& node, std::string& problem,
                              std::string& shown) {
  switch (type) {
    case ValueType::kDouble:
      if (node.is_integer()) return Value(static_cast<double>(node.as_integer()->get()));
      if (node.is_floating_point()) {
        const double x = node.as_floating_point()->get();
        if (std::isfinite(x)) return Value(x);
        problem = "expected a finite number";
        return std::nullopt;
      }
      problem = "expected a number";
      return std::nullopt;
    case ValueType::kInt:
      if (node.is_integer()) {
        if (std::optional<int> n = NarrowToInt(node.as_integer()->get())) {
          return Value(std::in_place_type<int>, *n);
        }
        problem = "integer out of range";
        return std::nullopt;
      }
      problem = "expected an integer";
      return std::nullopt;
    case ValueType::kBool:
      if (node.is_boolean()) return Value(node.as_boolean()->get());
      problem = "expected true or false";
      return std::nullopt;
    case ValueType::kString:
      if (node.is_string()) return Value(node.as_string()->get());
      // A bool reads as its name, for enum options that were bools (their aliases decide).
      if (node.is_boolean()) return Value(std::string(node.as_boolean()->get() ? "true" : "false"));
      problem = "expected a string";
      return std::nullopt;
    case ValueType::kIntList: {
      problem = "expected an array of integers";
      const toml::array* array = node.as_array();
      if (array == nullptr) return std::nullopt;
      std::vector<int> values;
      for (const toml::node& element : *array) {
        if (!element.is_integer()) return std::nullopt;
        std::optional<int> n = NarrowToInt(element.as_integer()->get());
        if (!n) return std::nullopt;
        values.push_back(*n);
      }
      return Value(std::move(values));
    }
    case ValueType::kUint64:
      if (node.is_integer() && node.as_integer()->get() >= 0) {
        return Value(static_cast<std::uint64_t>(node.as_integer()->get()));
      }
      // A seed beyond TOML's integers is written as a string (FormatTomlValue).
      if (node.is_string()) return config_internal::ParseValue(type, **node.as_string(), problem);
      problem = "expected a non-negative integer";
      return std::nullopt;
    case ValueType::kStringList: {
      problem = "expected an array of strings";
      const toml::array* array = node.as_array();
      if (array == nullptr) return std::nullopt;
      std::vector<std::string> values;
      for (const toml::node& element : *array) {
        if (!element.is_string()) return std::nullopt;
        values.push_back(element.as_string()->get());
      }
      return Value(std::move(values));
    }
    case ValueType::kFleet: {
      std::optional<std::vector<int>> sizes;
      if (node.is_string()) {
        shown = Quoted(node.as_string()->get());
        sizes = ParseFleetSpec(node.as_string()->get(), problem);
      } else if (const toml::array* array = node.as_array()) {
        std::vector<long long> values;
        for (const toml::node& element : *array) {
          if (!element.is_integer()) {
            problem = "expected an array of integers";
            return std::nullopt;
          }
          values.push_back(element.as_integer()->get());
        }
        shown = "'" + shown + "'";
        sizes = CheckFleetSizes(values, problem);
      } else {
        problem = "expected an array of integers or a spec like \"2:20:2\"";
      }
      if (!sizes) return std::nullopt;
      return Value(std::move(*sizes));
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// Sources.

std::string ReadConfigFile(const std::string& path) {
  try {
    return ReadFile(path);
  } catch (const ReadError& e) {
    Fail(std::string(e.what()).replace(0, std::strlen("cannot read "), "cannot read config file "));
  }
}

void ApplyToml(const toml::table& root, Config& config,
               const std::vector<std::string>& foreign_tables) {
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    if (std::find(foreign_tables.begin(), foreign_tables.end(), section) != foreign_tables.end()) {
      continue;
    }
    if (!config_internal::IsSection(section)) {
      FailUnknownSection(section, Where(section_key.source()));
    }
    const toml::table* table = section_node.as_table();
    if (table == nullptr) {
      Fail(Where(section_node.source()) + Quoted(section) + " must be a table ([" + section +
           "]), not " + TomlText(section_node));
    }
    for (const auto& [name_key, node] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const ConfigEntry& entry = EntryOrFail(key, Where(name_key.source()));
      std::string problem, shown = TomlText(node);
      const std::optional<Value> value = FromToml(entry.type, node, problem, shown);
      if (!value) Fail(Where(node.source()) + key + " = " + shown + ": " + problem);
      Assign(entry, config, *value, Where(node.source()));
    }
  }
}

toml::table ParseToml(std::string_view text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& error) {
    // The description quotes the offending character, which may be a newline.
    Fail(Where(error.source()) + OneLine(std::string(error.description())));
  }
}

void ApplyOverride(std::string_view assignment, Config& config) {
  const std::size_t equals = assignment.find('=');
  std::string_view key = equals == std::string_view::npos ? "" : assignment.substr(0, equals);
  while (!key.empty() && key.back() == ' ') key.remove_suffix(1);
  while (!key.empty() && key.front() == ' ') key.remove_prefix(1);
  if (key.empty()) Fail("--set " + Quoted(assignment) + ": expected key=value");
  SetConfigValue(config, key, assignment.substr(equals + 1));
}

// The value of the last `key=value` of `overrides` for `key`, trimmed; nullopt if none sets it.
std::optional<std::string> OverrideOf(const std::vector<std::string>& overrides,
                                      std::string_view key) {
  std::optional<std::string> value;
  for (const std::string& assignment : overrides) {
    const std::size_t equals = assignment.find('=');
    if (equals == std::string::npos) continue;
    if (Trim(std::string_view(assignment).substr(0, equals)) == key) {
      value = std::string(Trim(std::string_view(assignment).substr(equals + 1)));
    }
  }
  return value;
}

// ---------------------------------------------------------------------------------------
// Validation helpers: "key = value".

void Require(bool ok, const std::string& message) {
  if (!ok) Fail(message);
}

}  // namespace

void SetConfigValue(Config& config, std::string_view key, std::string_view value) {
  const ConfigEntry& entry = EntryOrFail(key);
  std::string problem;
  const std::optional<Value> parsed = config_internal::ParseValue(entry.type, value, problem);
  if (!parsed) Fail(entry.key + " = " + Quoted(value) + ": " + problem);
  Assign(entry, config, *parsed, "");
}

std::string GetConfigValue(const Config& config, std::string_view key) {
  return FormatValue(EntryOrFail(key).get(config));
}

std::vector<std::string> ConfigKeys() {
  std::vector<std::string> keys;
  for (const ConfigEntry& entry : Entries()) keys.push_back(entry.key);
  return keys;
}

Config LoadConfig(const std::optional<std::string>& toml_path,
                  const std::vector<std::string>& overrides,
                  const std::vector<std::string>& foreign_tables,
                  const std::optional<std::string>& world) {
  if (!toml_path) return LoadConfigText("", "<defaults>", overrides, foreign_tables, world);
  return LoadConfigText(ReadConfigFile(*toml_path), *toml_path, overrides, foreign_tables, world);
}

Config LoadConfigText(std::string_view toml_text, const std::string& origin,
                      const std::vector<std::string>& overrides,
                      const std::vector<std::string>& foreign_tables,
                      const std::optional<std::string>& world) {
  const toml::table root = ParseToml(toml_text, origin);
  // The world named after the file (the caller's, else the last --set sweep.world) is laid
  // over the file; one named only by the file's own [sweep] table goes under the file, so that
  // the file's [channel] and [trial] keys refine its world (and a written config reads back).
  std::optional<std::string> after = world;
  if (!after) after = OverrideOf(overrides, "sweep.world");
  std::string under;
  const bool reads_sweep =
      std::find(foreign_tables.begin(), foreign_tables.end(), "sweep") == foreign_tables.end();
  if (!after && reads_sweep) {
    if (const toml::table* sweep = root["sweep"].as_table()) {
      if (const toml::node* w = sweep->get("world"); w != nullptr && w->is_string()) {
        under = w->as_string()->get();
      }
    }
  }
  Config config;
  if (!under.empty()) ApplyWorld(config, under, "sweep.world");
  ApplyToml(root, config, foreign_tables);
  if (after && !after->empty()) ApplyWorld(config, *after, world ? "--world" : "sweep.world");
  return ApplyOverrides(std::move(config), overrides);
}

Config OverlayTable(Config base, std::string_view toml_text, const std::string& origin,
                    std::string_view table, const std::vector<std::string>& foreign_tables) {
  const toml::table root = ParseToml(toml_text, origin);
  toml::table only;
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(foreign_tables.begin(), foreign_tables.end(), name) != foreign_tables.end()) {
      continue;
    }
    if (name != table) {
      Fail(Where(key.source()) + "[" + name + "]: only [" + std::string(table) +
           "] may be set here (the other sections are the sweep's own)");
    }
    only.insert(key, node);
  }
  ApplyToml(only, base, {});
  ValidateConfig(base);
  return base;
}

namespace {
struct Preset {
  const char* name;
  const char* text;
};
constexpr Preset kPresets[] = {
#include "config_presets.inc"
};
}  // namespace

std::optional<std::string_view> PresetText(std::string_view name) {
  for (const Preset& p : kPresets) {
    if (name == p.name) return std::string_view(p.text);
  }
  return std::nullopt;
}

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

namespace {
constexpr Preset kWorlds[] = {
#include "config_worlds.inc"
};

bool IsWorldFile(std::string_view world) {
  return world.size() > 5 && world.substr(world.size() - 5) == ".toml";
}
}  // namespace

std::vector<std::string> WorldNames() {
  std::vector<std::string> names;
  for (const Preset& w : kWorlds) names.emplace_back(w.name);
  return names;
}

std::optional<std::string_view> WorldText(std::string_view name) {
  for (const Preset& w : kWorlds) {
    if (name == w.name) return std::string_view(w.text);
  }
  return std::nullopt;
}

bool IsWorld(std::string_view world) { return IsWorldFile(world) || WorldText(world); }

void ApplyWorld(Config& config, std::string_view world, std::string_view what) {
  std::string text, origin;
  if (IsWorldFile(world)) {
    text = ReadConfigFile(std::string(world));
    origin = std::string(world);
  } else if (const std::optional<std::string_view> built_in = WorldText(world)) {
    text = std::string(*built_in);
    origin = "configs/worlds/" + std::string(world) + ".toml";
  } else {
    std::string names;
    for (const std::string& n : WorldNames()) names += (names.empty() ? "" : ", ") + n;
    Fail(std::string(what) + " = " + Quoted(world) + ": unknown world; expected one of " + names +
         " (configs/worlds/NAME.toml) or a FILE.toml");
  }
  const toml::table root = ParseToml(text, origin);
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (name != "channel" && name != "trial") {
      Fail(Where(key.source()) + "[" + name + "]: a world may set only [channel] and [trial]");
    }
  }
  ApplyToml(root, config, {});
}

Config ApplyOverrides(Config base, const std::vector<std::string>& overrides) {
  for (const std::string& assignment : overrides) ApplyOverride(assignment, base);
  ValidateConfig(base);
  return base;
}

void ValidateConfig(const Config& config) {
  // Single keys: finite numbers, then each key's own rule from the registry.
  for (const ConfigEntry& entry : Entries()) {
    const Value value = entry.get(config);
    if (const double* x = std::get_if<double>(&value); x != nullptr && !std::isfinite(*x)) {
      Fail(Show(config, entry.key) + ": must be a finite number");
    }
    if (!entry.rule.allows(value)) {
      Fail(Show(config, entry.key) + ": must be " + entry.rule.text);
    }
  }

  // Rules across keys.
  Require(config.mobility.speed_min_mps <= config.mobility.speed_max_mps,
          Show(config, "mobility.speed_min_mps") +
              " must be <= " + Show(config, "mobility.speed_max_mps"));
  const FlightParams& f = config.flight;
  Require(f.radius_min_m < f.radius_max_m, Show(config, "flight.radius_min_m") + " must be < " +
                                               Show(config, "flight.radius_max_m"));
  Require(f.height_min_m < f.height_max_m, Show(config, "flight.height_min_m") + " must be < " +
                                               Show(config, "flight.height_max_m"));
  Require(f.initial_height_m >= f.height_min_m && f.initial_height_m <= f.height_max_m,
          Show(config, "flight.initial_height_m") + " must be in [" +
              Show(config, "flight.height_min_m") + ", " + Show(config, "flight.height_max_m") +
              "]");

  const TrialParams& t = config.trial;
  Require(t.user_density_per_km2 <= kMaxUsersPerUav * t.uav_density_per_km2,
          Show(config, "trial.user_density_per_km2") +
              " must be <= " + ShortestDouble(kMaxUsersPerUav) + " x " +
              Show(config, "trial.uav_density_per_km2") + " (at most 1e5 expected users per UAV)");
  // A trial of U UAVs covers U / lambda_uav km^2 and so expects U lambda_user / lambda_uav
  // users; fewer than U would leave UAVs without a user (DrawTrial redraws, and would fail).
  Require(t.user_density_per_km2 >= t.uav_density_per_km2,
          Show(config, "trial.user_density_per_km2") +
              " must be >= " + Show(config, "trial.uav_density_per_km2") +
              " (a trial of U UAVs expects U x user/UAV density users, and needs at least U)");

  // The hotspot keys mean something only for Thomas users: set with PPP users they would be
  // silently ignored, so they are refused.
  if (t.users != UserModel::kThomas) {
    const TrialParams defaults;
    for (const auto& [key, changed] :
         {std::pair{"trial.cluster_density_per_km2",
                    t.cluster_density_per_km2 != defaults.cluster_density_per_km2},
          std::pair{"trial.cluster_sigma_m", t.cluster_sigma_m != defaults.cluster_sigma_m}}) {
      Require(!changed, Show(config, key) + " applies only to trial.users = 'thomas', not " +
                            Show(config, "trial.users"));
    }
  } else {
    // A parent's daughters are drawn one by one: cap their mean as the users per UAV are.
    Require(t.user_density_per_km2 <= kMaxUsersPerUav * t.cluster_density_per_km2,
            Show(config, "trial.user_density_per_km2") +
                " must be <= " + ShortestDouble(kMaxUsersPerUav) + " x " +
                Show(config, "trial.cluster_density_per_km2") +
                " (at most 1e5 expected users per hotspot)");
  }

  // The channel model's keys (model.md §11): a key that the chosen model or antenna does not
  // read would be silently ignored, so one set away from its default is refused, as the hotspot
  // keys are with PPP users.
  const ChannelParams& ch = config.channel;
  const ChannelParams channel_defaults;
  const auto refuse_changed = [&](std::initializer_list<std::pair<const char*, bool>> keys,
                                  const std::string& applies_to, const char* selector) {
    for (const auto& [key, changed] : keys) {
      Require(!changed, Show(config, key) + " applies only to " + applies_to + ", not " +
                            Show(config, selector));
    }
  };
  if (ch.model == ChannelModel::kPaper) {
    refuse_changed({{"channel.carrier_ghz", ch.carrier_ghz != channel_defaults.carrier_ghz},
                    {"channel.los", ch.los != channel_defaults.los}},
                   "channel.model = 'al-hourani', '3gpp-uma-av' or '3gpp-umi-av'", "channel.model");
  } else {
    refuse_changed(
        {{"channel.near_field_loss_db",
          ch.near_field_loss_db != channel_defaults.near_field_loss_db},
         {"channel.pathloss_exponent", ch.pathloss_exponent != channel_defaults.pathloss_exponent}},
        "channel.model = 'paper'", "channel.model");
  }
  if (ch.los != LosMode::kSampled) {
    refuse_changed(
        {{"channel.decorrelation_m", ch.decorrelation_m != channel_defaults.decorrelation_m}},
        "channel.los = 'sampled'", "channel.los");
  }
  if (ch.model != ChannelModel::kAlHourani) {
    refuse_changed({{"channel.environment", ch.environment != channel_defaults.environment}},
                   "channel.model = 'al-hourani'", "channel.model");
  }
  if (ch.antenna != AntennaPattern::kCone) {
    refuse_changed({{"channel.beamwidth_deg", ch.beamwidth_deg != channel_defaults.beamwidth_deg},
                    {"channel.gain_slope_db", ch.gain_slope_db != channel_defaults.gain_slope_db},
                    {"channel.gain_floor_db", ch.gain_floor_db != channel_defaults.gain_floor_db}},
                   "channel.antenna = 'cone'", "channel.antenna");
  }

  const DdqnParams& d = config.ddqn;
  Require(d.replay_capacity >= d.batch_size,
          Show(config, "ddqn.replay_capacity") + " must be >= " + Show(config, "ddqn.batch_size"));
  Require(
      d.warmup_transitions >= d.batch_size,
      Show(config, "ddqn.warmup_transitions") + " must be >= " + Show(config, "ddqn.batch_size"));
  Require(d.warmup_transitions <= d.replay_capacity,
          Show(config, "ddqn.warmup_transitions") +
              " must be <= " + Show(config, "ddqn.replay_capacity"));
  Require(d.shared_updates == SharedUpdates::kOne || d.shared_parameters,
          Show(config, "ddqn.shared_updates") + " needs ddqn.shared_parameters = true, not " +
              Show(config, "ddqn.shared_parameters"));
  // Decisions per episode: t = 1, 1 + k, ... <= T - 1; n_step needs n of them.
  const int decisions = f.steps < 2 ? 0 : (f.steps - 2) / d.action_repeat + 1;
  Require(d.n_step == 1 || d.n_step <= decisions,
          Show(config, "ddqn.n_step") + " must be <= the decisions per episode, " +
              std::to_string(decisions) + " (" + Show(config, "flight.steps") + ", " +
              Show(config, "ddqn.action_repeat") + ")");
  Require(d.epsilon_min <= d.epsilon_start,
          Show(config, "ddqn.epsilon_min") + " must be <= " + Show(config, "ddqn.epsilon_start"));
  // Replay memory per agent: capacity x stacked input, StateFeatures per state (16, or 44 with
  // one-hot actions; model.md §7), the encoder's own count.
  const int features = StateFeatures(d.action_encoding);
  const double replay_values = static_cast<double>(d.replay_capacity) * d.state_stack * features;
  Require(replay_values <= kMaxReplayValues, Show(config, "ddqn.replay_capacity") + " x " +
                                                 Show(config, "ddqn.state_stack") + " x " +
                                                 std::to_string(features) + " state features (" +
                                                 Show(config, "ddqn.action_encoding") +
                                                 ") must be <= 1e8 stored state values per agent");
}

std::string ConfigReference() {
  struct Row {
    std::string key, type, default_value, allowed, help;
  };
  std::vector<Row> rows = {{"KEY", "TYPE", "DEFAULT", "ALLOWED", "DESCRIPTION [UNIT]"}};
  const Config defaults;
  for (const ConfigEntry& entry : Entries()) {
    rows.push_back({entry.key, std::string(config_internal::TypeName(entry.type)),
                    FormatValue(entry.get(defaults)), entry.rule.text, entry.help});
  }
  std::size_t widths[4] = {0, 0, 0, 0};
  for (const Row& row : rows) {
    widths[0] = std::max(widths[0], row.key.size());
    widths[1] = std::max(widths[1], row.type.size());
    widths[2] = std::max(widths[2], row.default_value.size());
    widths[3] = std::max(widths[3], row.allowed.size());
  }
  const auto pad = [](const std::string& s, std::size_t width) {
    return s + std::string(width - s.size() + 2, ' ');
  };
  std::string out;
  std::string section;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    if (i > 0 && Entries()[i - 1].section != section) {
      section = Entries()[i - 1].section;
      const auto& info = *std::find_if(Sections().begin(), Sections().end(),
                                       [&](const auto& s) { return s.name == section; });
      out += "\n[" + section + "]  " + info.help + "\n";
    }
    out += pad(row.key, widths[0]) + pad(row.type, widths[1]) + pad(row.default_value, widths[2]) +
           pad(row.allowed, widths[3]) + row.help + "\n";
  }
  return out;
}

std::string ConfigToToml(const Config& config) {
  std::string out =
      "# fwuav configuration (TOML). Every key is optional: a key left out keeps its default.\n"
      "# Load with --config FILE; override single keys with --set section.key=value.\n";
  std::string section;
  for (const ConfigEntry& entry : Entries()) {
    if (entry.section != section) {
      section = entry.section;
      const auto& info = *std::find_if(Sections().begin(), Sections().end(),
                                       [&](const auto& s) { return s.name == section; });
      out += "\n# " + info.help + "\n[" + section + "]\n";
    }
    out += "# " + entry.help + (entry.rule.text.empty() ? "" : "; " + entry.rule.text) + "\n";
    out += entry.name + " = " + FormatTomlValue(entry.get(config)) + "\n";
  }
  return out;
}

}  // namespace fwuav
