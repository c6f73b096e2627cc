#include "cli/common_options.h"

#include <limits>

namespace fwuav {

void AddCommonOptions(CLI::App& cmd, CommonOptions& o) {
  CLI::Option* config =
      cmd.add_option("--config", o.config_path,
                     "TOML configuration file (see `fwuav config --list`); a preset file's "
                     "[sweep] table is ignored")
          ->check(CLI::ExistingFile);
  std::string names;
  for (const std::string& n : PresetNames()) names += (names.empty() ? "" : ", ") + n;
  cmd.add_option("--preset", o.preset,
                 "Built-in configuration configs/NAME.toml (" + names + "), instead of --config")
      ->excludes(config);
  cmd.add_option("--world", o.world, WorldHelp());
  cmd.add_option(
         "--set", o.overrides,
         "Override one parameter, KEY=VALUE (repeatable), e.g. --set channel.bandwidth_hz=10e6")
      ->allow_extra_args(false);
  AddIntegerOption<std::uint64_t>(cmd, "--seed", o.seed, "Seed of every random draw of the run", 0,
                                  std::numeric_limits<std::uint64_t>::max())
      ->capture_default_str();
  AddIntegerOption(cmd, "--steps", o.steps, "Timesteps T per episode (flight.steps)", 1, kMaxSteps);
  cmd.add_option("--out", o.out, "Output folder (created if missing)")->required();
  AddIntegerOption(cmd, "--threads", o.threads, "Worker threads (results do not depend on it)", 1,
                   256)
      ->capture_default_str();
}

std::vector<std::string> Overrides(const CommonOptions& o) {
  std::vector<std::string> overrides = o.overrides;
  if (o.steps) overrides.push_back("flight.steps=" + std::to_string(*o.steps));
  return overrides;
}

std::string WorldHelp() {
  std::string names;
  for (const std::string& n : WorldNames()) names += (names.empty() ? "" : ", ") + n;
  return "Named world configs/worlds/NAME.toml (" + names +
         ") or a world FILE.toml: its [channel] and [trial] tables laid over the preset or "
         "--config file, before --set";
}

Config BuildConfig(const CommonOptions& o) {
  const std::string world = WorldName(o);
  if (o.preset) {
    const std::optional<std::string_view> text = PresetText(*o.preset);
    if (!text) {
      std::string names;
      for (const std::string& n : PresetNames()) names += (names.empty() ? "" : ", ") + n;
      throw UsageError("--preset = '" + *o.preset + "': expected one of " + names);
    }
    return LoadConfigText(*text, "configs/" + *o.preset + ".toml", Overrides(o), {"sweep"}, world);
  }
  return LoadConfig(o.config_path, Overrides(o), {"sweep"}, world);
}

}  // namespace fwuav
