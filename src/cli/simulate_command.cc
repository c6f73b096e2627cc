#include "cli/simulate_command.h"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "agents/heuristics.h"
#include "agents/oracle_transit.h"
#include "cli/progress_line.h"
#include "config/config.h"
#include "experiments/output.h"
#include "experiments/simulate.h"
#include "experiments/train.h"
#include "nn/safetensors.h"
#include "sim/scenario.h"

namespace fwuav {
namespace {

// The run configuration of a command that flies a trained fleet: the checkpoint's own
// configuration (its network must match the weights), under the user's --config/--set/--steps.
Config EvaluationConfig(const CommonOptions& o, const Checkpoint& checkpoint) {
  if (HasConfigSource(o)) {
    Config c = BuildConfig(o);
    c.ddqn = checkpoint.config.ddqn;
    return c;
  }
  Config c = checkpoint.config;
  if (o.world) ApplyWorld(c, *o.world);  // before --set, as over a preset
  return ApplyOverrides(std::move(c), Overrides(o));
}

Checkpoint LoadCheckpointOrUsage(const std::string& path) {
  try {
    return LoadCheckpoint(path);
  } catch (const FormatError& e) {
    throw UsageError(std::string("--checkpoint = '") + path + "': " + e.what());
  }
}

}  // namespace

CLI::App* AddSimulateCommand(CLI::App& app, SimulateOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run flight strategies on random trials (or one scenario file) and compare "
      "them, normalised to the min-radius orbit on each trial");
  cmd->add_option(
         "--strategy", o.strategy,
         "min-radius, hover, random-walk, energy-saving, oracle, oracle-transit, ddqn (with "
         "--checkpoint), or all (every heuristic, plus ddqn with --checkpoint, plus both oracles "
         "with --oracle-trials)")
      ->required();
  AddIntegerOption(*cmd, "--uavs", o.uavs, "Fleet size U", 1, kMaxUavs)->capture_default_str();
  AddIntegerOption(*cmd, "--episodes", o.episodes, "Trials (episodes) to run", 1, kMaxEpisodes)
      ->capture_default_str();
  cmd->add_option("--scenario", o.scenario, "Scenario JSON file: one given trial (model.md §10)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--log-steps", o.log_steps, "Also write steps.csv (always on with --scenario)");
  AddCommonOptions(*cmd, o.common);
  AddIntegerOption(*cmd, "--oracle-trials", o.oracle_trials,
                   "With --strategy all: also run oracle and oracle-transit (the best static "
                   "orbits found, a reference for learners; slow; [oracle] sets its search) on "
                   "the first K episodes",
                   0, kMaxEpisodes);
  cmd->add_option("--checkpoint", o.checkpoint,
                  "Checkpoint file or train folder, for --strategy ddqn (or all, which adds ddqn)");
  return cmd;
}

CLI::App* AddEvaluateCommand(CLI::App& app, SimulateOptions& o) {
  o.strategy = "all";
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Evaluate a trained fleet greedily (epsilon = 0, no learning) beside every "
      "heuristic on fresh trials");
  cmd->add_option("--checkpoint", o.checkpoint, "Checkpoint file or train folder (its latest)")
      ->required();
  AddIntegerOption(*cmd, "--uavs", o.uavs, "Fleet size U (must be the checkpoint's)", 1, kMaxUavs);
  AddIntegerOption(*cmd, "--episodes", o.episodes, "Fresh trials to evaluate on", 1, kMaxEpisodes)
      ->capture_default_str();
  cmd->add_flag("--log-steps", o.log_steps, "Also write steps.csv");
  AddIntegerOption(*cmd, "--oracle-trials", o.oracle_trials,
                   "Also run oracle and oracle-transit (slow) on the first K episodes", 0,
                   kMaxEpisodes);
  AddCommonOptions(*cmd, o.common);
  return cmd;
}

int RunSimulateCommand(const SimulateOptions& o, const CLI::App& cmd) {
  std::optional<Checkpoint> checkpoint;
  if (o.checkpoint) checkpoint = LoadCheckpointOrUsage(*o.checkpoint);
  Config config = checkpoint ? EvaluationConfig(o.common, *checkpoint) : BuildConfig(o.common);
  std::vector<std::string> strategies;
  if (o.strategy == "all") {
    strategies = HeuristicNames();
    if (checkpoint) strategies.insert(strategies.begin(), checkpoint->config.ddqn.name);
    if (o.oracle_trials > 0) {
      strategies.insert(strategies.end(), OracleNames().begin(), OracleNames().end());
    }
  } else if (MakeHeuristic(o.strategy, config.flight) || IsOracle(o.strategy)) {
    strategies = {o.strategy};
  } else if (o.strategy == "ddqn" || (checkpoint && o.strategy == checkpoint->config.ddqn.name)) {
    // "ddqn" is whatever learner the checkpoint holds; its rows carry the learner's name.
    if (!checkpoint)
      throw UsageError("--strategy = 'ddqn': needs --checkpoint FILE_OR_TRAIN_FOLDER");
    strategies = {checkpoint->config.ddqn.name};
  } else {
    throw UsageError(
        "--strategy = '" + o.strategy +
        "': expected one of ddqn, min-radius, hover, random-walk, energy-saving, oracle, "
        "oracle-transit, all");
  }
  SimulateRequest request;
  request.strategies = strategies;
  request.uavs = o.uavs;
  request.episodes = o.episodes;
  request.seed = o.common.seed;
  request.threads = o.common.threads;
  request.log_steps = o.log_steps || o.scenario.has_value();
  request.make_policy =
      checkpoint ? CheckpointPolicyFactory(*checkpoint, config) : BaselineFactory(config);
  if (!IsOracle(o.strategy)) request.oracle_trials = o.oracle_trials;
  if (checkpoint && !cmd.count("--uavs")) request.uavs = checkpoint->uavs;
  if (o.scenario) {
    request.scenario = LoadScenario(*o.scenario, config.flight, config.trial);
    if (cmd.count("--uavs") && o.uavs != request.scenario->uavs()) {
      throw UsageError("--uavs = " + std::to_string(o.uavs) + ": the scenario has " +
                       std::to_string(request.scenario->uavs()) + " UAVs");
    }
    request.uavs = request.scenario->uavs();
  }
  if (checkpoint && request.uavs != checkpoint->uavs) {
    throw UsageError("--uavs = " + std::to_string(request.uavs) + ": the checkpoint's fleet has " +
                     std::to_string(checkpoint->uavs) + " UAVs");
  }
  // A progress line on stderr: in place on a terminal, every 10 % otherwise.
  const ProgressLine progress(::isatty(STDERR_FILENO) == 1);
  request.progress = [&progress, label = cmd.get_name(), last = -1](int done, int total) mutable {
    if (done == last) return;  // RunSimulate's final call may repeat the last count
    last = done;
    progress.Report(done, total, "%s: %d/%d episodes (%3.0f %%), %.0f s elapsed, ETA %.0f s",
                    label.c_str(), done, total, 100.0 * done / std::max(1, total),
                    progress.ElapsedSeconds(), progress.EtaSeconds(done, total));
  };

  // All input is valid: from here on failures are exit 1.
  const SimulateResult result = RunSimulate(config, request);
  EnsureDirectory(o.common.out);
  nlohmann::json run = {{"strategies", strategies},
                        {"uavs", request.uavs},
                        {"episodes", o.episodes},
                        {"scenario", o.scenario ? *o.scenario : ""},
                        {"checkpoint", o.checkpoint ? *o.checkpoint : ""},
                        {"world", WorldName(o.common)},
                        {"threads", o.common.threads}};
  WriteFileAtomic(o.common.out + "/episodes.csv", EpisodesCsv(result.episodes));
  if (request.log_steps) WriteFileAtomic(o.common.out + "/steps.csv", StepsCsv(result.steps));
  WriteFileAtomic(o.common.out + "/config.json",
                  RunConfigJson(config, cmd.get_name(), o.common.seed, run).dump(2) + "\n");
  std::cout << SummaryTable(result.episodes, strategies);
  std::cout << "wrote " << o.common.out << "/episodes.csv"
            << (request.log_steps ? ", steps.csv" : "") << ", config.json\n";
  return 0;
}

}  // namespace fwuav
