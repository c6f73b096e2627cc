#ifndef FWUAV_CLI_SWEEP_COMMAND_H_
#define FWUAV_CLI_SWEEP_COMMAND_H_

// `fwuav sweep`: declared here, called from main.cc.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fwuav {

struct SweepCommandOptions {
  std::optional<std::string> preset;       // paper | quick
  std::optional<std::string> config_path;  // a config TOML, may hold a [sweep] table
  std::vector<std::string> overrides;      // --set KEY=VALUE
  std::optional<std::string> uavs;         // 2:20:2 or 2,4,6
  std::optional<int> train_episodes, eval_episodes, seeds, steps, log_steps_uavs,
      log_steps_episodes, oracle_trials;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> learners;  // ddqn,improved,FILE.toml
  std::optional<std::string> world;     // --world NAME (sweep.world)
  int threads = 0;                      // 0: this node's cores / this node's ranks
  int checkpoint_every = 10;
  std::string out;
};

// Declares the `sweep` subcommand and its options on `app`.
CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& o);

// Runs it. Throws InputError for bad input (exit 2), anything else for exit 1.
int RunSweepCommand(const SweepCommandOptions& o);

}  // namespace fwuav

#endif  // FWUAV_CLI_SWEEP_COMMAND_H_
