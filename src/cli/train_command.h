#ifndef FWUAV_CLI_TRAIN_COMMAND_H_
#define FWUAV_CLI_TRAIN_COMMAND_H_

// `fwuav train`: the multi-agent Dueling DQN, trained into --out (resumable).

#include <CLI/CLI.hpp>

#include "cli/common_options.h"

namespace fwuav {

struct TrainOptions {
  CommonOptions common;
  int uavs = 10;
  int episodes = 500;
  int checkpoint_every = 10;
  bool resume = false;
};

// Declares the `train` subcommand and its options on `app`.
CLI::App* AddTrainCommand(CLI::App& app, TrainOptions& o);

// Runs it. Throws InputError for bad input (exit 2).
int RunTrainCommand(const TrainOptions& o);

}  // namespace fwuav

#endif  // FWUAV_CLI_TRAIN_COMMAND_H_
