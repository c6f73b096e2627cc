#ifndef FWUAV_CONFIG_CONFIG_H_
#define FWUAV_CONFIG_CONFIG_H_

// The run configuration: every tunable parameter of the simulator and the learner, gathered
// by section, with one way in (defaults <- TOML file <- `--set key=value` overrides) and
// three ways out (config.json of every run, an editable TOML file, a reference table).
//
// Keys are `section.member`, e.g. `channel.bandwidth_hz`, `flight.steps`,
// `ddqn.trunk_layers`. The list of keys, their types, help lines and allowed ranges is
// declared once, in config_registry.cc; everything here is driven by that table.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "agents/ddqn_params.h"
#include "agents/oracle_params.h"
#include "config/sweep_params.h"
#include "model/channel_params.h"
#include "model/energy_params.h"
#include "sim/sim_params.h"
#include "util/errors.h"

namespace fwuav {

// All parameters of a run. Members are the sections; their names are the section names.
struct Config {
  TrialParams trial;
  FlightParams flight;
  ChannelParams channel;
  FixedWingParams fixed_wing;
  HoverParams hover;
  DdqnParams ddqn;
  MobilityParams mobility;
  OracleParams oracle;  // the oracles' search (beyond the paper)
  // Read by `fwuav sweep` only. Train, simulate and evaluate (and the Python package) load a
  // file with foreign_tables = {"sweep"}, so that their runs keep these defaults.
  SweepParams sweep;
};

// A bad configuration: unknown key or section, a value of the wrong type or out of range,
// an unreadable or malformed file. what() is one line that starts with "config: " and names
// the offending key and value (and the file:line:col when it came from a TOML file), e.g.
//   config: channel.pathloss_exponent = 'abc': expected a number
//   config: unknown key 'channel.bandwith_hz' (did you mean 'channel.bandwidth_hz'?)
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Builds the configuration of a run: the defaults, then the TOML file at `toml_path` (if
// given; sections are tables, every key optional), then the named world (below), then each
// `key=value` of `overrides` in order (a later override wins), then ValidateConfig. Top-level
// tables named in `foreign_tables` are skipped (train, simulate and evaluate skip a preset's
// "sweep", which only `fwuav sweep` reads); an unknown table is an error. Throws ConfigError,
// nothing else.
// The world: `world` if given ("" none; train, simulate, evaluate pass their --world), else the
// last `sweep.world=NAME` of `overrides` (how `fwuav sweep --world` arrives); either is laid over
// the file (ApplyWorld). Else a `world` in the file's own [sweep] table (when it is read) is laid
// under the file, so that the file's [channel] and [trial] keys refine it.
Config LoadConfig(const std::optional<std::string>& toml_path,
                  const std::vector<std::string>& overrides,
                  const std::vector<std::string>& foreign_tables = {},
                  const std::optional<std::string>& world = std::nullopt);

// LoadConfig from TOML text; `origin` (a path, "configs/quick.toml") prefixes its messages.
Config LoadConfigText(std::string_view toml_text, const std::string& origin,
                      const std::vector<std::string>& overrides,
                      const std::vector<std::string>& foreign_tables = {},
                      const std::optional<std::string>& world = std::nullopt);

// The named worlds, configs/worlds/<name>.toml compiled in (sorted: "dense-urban", "hotspots",
// "paper", "uma-av-sampled", "urban", "urban-hotspots", "urban-power"), and the text
// of one (nullopt for an unknown name). A world holds only [channel] and [trial] tables.
std::vector<std::string> WorldNames();
std::optional<std::string_view> WorldText(std::string_view name);

// Whether `world` names a world: a built-in name, or a path ending in ".toml" (not read here).
bool IsWorld(std::string_view world);

// Lays world `world` over `config` (no validation): a built-in name, or a path ending in
// ".toml" read from disk. Throws ConfigError for an unknown name ("WHAT = 'NAME': unknown
// world; expected one of ..."), an unreadable or malformed file, or a table other than
// [channel] and [trial] (naming the file and the table). `what` names the source of the name
// in messages ("--world", "sweep.world").
void ApplyWorld(Config& config, std::string_view world, std::string_view what = "--world");

// `base` with the keys of one table of the TOML text (e.g. [ddqn]) applied on top, then
// ValidateConfig: how a sweep's extra learner (a preset or a file) is laid over the sweep's
// configuration. Tables named in `foreign_tables` are skipped; any other table is refused
// (ConfigError naming it), so that a learner cannot change the world it is compared in.
Config OverlayTable(Config base, std::string_view toml_text, const std::string& origin,
                    std::string_view table, const std::vector<std::string>& foreign_tables = {});

// The built-in presets, configs/<name>.toml compiled in: their names ("paper", "quick") and
// the text of one (nullopt for an unknown name). A preset may hold a [sweep] table: pass
// {"sweep"} as foreign_tables to load one as the configuration of a single run.
std::vector<std::string> PresetNames();
std::optional<std::string_view> PresetText(std::string_view name);

// `base` with each `key=value` of `overrides` applied in order, as LoadConfig applies them,
// then ValidateConfig (e.g. a checkpoint's configuration under a run's --set options).
Config ApplyOverrides(Config base, const std::vector<std::string>& overrides);

// Checks every single-key range and every cross-key rule (r_min < r_max, batch_size <=
// warmup_transitions <= replay_capacity, ...), including caps on sizes so that no config can
// ask for unbounded memory. Throws ConfigError naming the keys and values at the first
// violation.
void ValidateConfig(const Config& config);

// Sets one key from its textual form, as `--set key=value` does (no validation):
// numbers accept `10e6`, `1e-3`; integers reject `2.5`; bools are `true`/`false`; integer
// lists are `64,64,64` or `[64, 64]`; strings are taken as given. Non-finite numbers are
// rejected. Throws ConfigError for an unknown key or a value that does not parse.
void SetConfigValue(Config& config, std::string_view key, std::string_view value);

// The value of one key in the textual form SetConfigValue accepts (numbers in the shortest
// form that reads back exactly). Throws ConfigError for an unknown key.
std::string GetConfigValue(const Config& config, std::string_view key);

// Every key, `section.member`, in declaration order.
std::vector<std::string> ConfigKeys();

// Every parameter, nested by section: {"channel": {"bandwidth_hz": 2e7, ...}, ...}.
// The caller adds run metadata (seed, version) beside the sections.
nlohmann::json ConfigToJson(const Config& config);

// The inverse of ConfigToJson, strict: every top-level member must be a known section and
// every member of a section a known key of the right type (missing keys keep their
// defaults); then ValidateConfig. Run metadata added beside the sections (seed, version) must
// be removed first. `source`, if not empty, prefixes the error messages (e.g. the file name).
Config ConfigFromJson(const nlohmann::json& json, std::string_view source = {});

// A human-readable table of every key: type, default, allowed values, help with unit.
std::string ConfigReference();

// A complete, commented TOML file holding `config`; LoadConfig reads it back exactly.
std::string ConfigToToml(const Config& config);

}  // namespace fwuav

#endif  // FWUAV_CONFIG_CONFIG_H_
