#ifndef FWUAV_CLI_SIMULATE_COMMAND_H_
#define FWUAV_CLI_SIMULATE_COMMAND_H_

// `fwuav simulate` (strategies on random trials or a scenario) and `fwuav evaluate` (a trained
// fleet beside every heuristic): one runner, two sets of options.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "cli/common_options.h"

namespace fwuav {

struct SimulateOptions {
  CommonOptions common;
  std::string strategy;
  int uavs = 10;
  int episodes = 1;
  std::optional<std::string> scenario;
  std::optional<std::string> checkpoint;
  bool log_steps = false;
  int oracle_trials = 0;
};

// Declare the subcommands and their options on `app`.
CLI::App* AddSimulateCommand(CLI::App& app, SimulateOptions& o);
CLI::App* AddEvaluateCommand(CLI::App& app, SimulateOptions& o);  // sets o.strategy = "all"

// Runs either (`cmd` is the parsed subcommand). Throws InputError for bad input (exit 2).
int RunSimulateCommand(const SimulateOptions& o, const CLI::App& cmd);

}  // namespace fwuav

#endif  // FWUAV_CLI_SIMULATE_COMMAND_H_
