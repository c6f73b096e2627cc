#include "cli/train_command.h"

#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/progress_line.h"
#include "config/config.h"
#include "experiments/output.h"
#include "experiments/train.h"

namespace fwuav {

CLI::App* AddTrainCommand(CLI::App& app, TrainOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train the multi-agent Dueling DQN: each episode a fresh trial; ddqn (with "
      "exploration) and every heuristic on it, normalised to min-radius, into training.csv");
  AddIntegerOption(*cmd, "--uavs", o.uavs, "Fleet size U", 1, kMaxUavs)->capture_default_str();
  AddIntegerOption(*cmd, "--episodes", o.episodes, "Training episodes (total, also when resuming)",
                   1, kMaxEpisodes)
      ->capture_default_str();
  AddIntegerOption(*cmd, "--checkpoint-every", o.checkpoint_every, "Episodes between checkpoints",
                   1, kMaxEpisodes)
      ->capture_default_str();
  cmd->add_flag("--resume", o.resume, "Continue the interrupted run in --out");
  AddCommonOptions(*cmd, o.common);
  return cmd;
}

int RunTrainCommand(const TrainOptions& o) {
  const Config config = BuildConfig(o.common);
  TrainRequest request;
  request.uavs = o.uavs;
  request.episodes = o.episodes;
  request.seed = o.common.seed;
  request.out = o.common.out;
  request.checkpoint_every = o.checkpoint_every;
  request.resume = o.resume;
  request.threads = o.common.threads;
  // A progress line on stderr every episode when it is a terminal, every 10 % otherwise.
  const ProgressLine progress(::isatty(STDERR_FILENO) == 1);
  request.progress = [&](int done, int total, double epsilon, double recent) {
    progress.Report(done, total,
                    "train: episode %d/%d  epsilon %.4f  %s norm EE (last 10) %.4f  "
                    "%.0f s elapsed, ETA %.0f s",
                    done, total, epsilon, config.ddqn.name.c_str(), recent,
                    progress.ElapsedSeconds(), progress.EtaSeconds(done, total));
  };
  nlohmann::json run = {{"uavs", o.uavs},
                        {"episodes", o.episodes},
                        {"checkpoint_every", o.checkpoint_every},
                        {"world", WorldName(o.common)},
                        {"threads", o.common.threads}};
  request.config_json = RunConfigJson(config, "train", o.common.seed, run).dump(2) + "\n";
  const std::string ckpt = RunTrain(config, request);
  std::cout << "wrote " << o.common.out << "/training.csv, " << ckpt << "\n";
  return 0;
}

}  // namespace fwuav
