#ifndef FWUAV_CLI_CONFIG_COMMAND_H_
#define FWUAV_CLI_CONFIG_COMMAND_H_

// `fwuav config`: the configuration a run would use, as TOML, or the parameter reference.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace fwuav {

struct ConfigOptions {
  std::optional<std::string> config_path;
  std::vector<std::string> overrides;
  std::optional<std::string> world;  // --world NAME, laid over the file and under --set
  bool list = false;
};

// Declares the `config` subcommand and its options on `app`.
CLI::App* AddConfigCommand(CLI::App& app, ConfigOptions& o);

// Runs it. Throws InputError (a ConfigError) for bad input (exit 2).
int RunConfigCommand(const ConfigOptions& o);

}  // namespace fwuav

#endif  // FWUAV_CLI_CONFIG_COMMAND_H_
