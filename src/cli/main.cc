// fwuav: the command-line program. Every subcommand and option is declared here, with its
// default and help; `fwuav --help` and `fwuav SUBCOMMAND --help` are the user's manual.
//
// Exit status (SPEC §10): 0 success; 2 bad input (unknown option, bad value, unreadable or
// malformed file), with one line on stderr naming the key and value, and no output written;
// 1 any other failure. Outputs are written atomically, so a failed run never leaves a
// half-written file under a final name.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "agents/heuristics.h"
#include "cli/progress_line.h"
#include "cli/sweep_command.h"
#include "config/config.h"
#include "experiments/output.h"
#include "experiments/simulate.h"
#include "experiments/train.h"
#include "nn/safetensors.h"
#include "sim/scenario.h"

namespace fwuav {
namespace {

// Bad input found after parsing (exit 2).
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

// Options every run-producing command shares.
struct CommonOptions {
  std::optional<std::string> config_path;
  std::vector<std::string> overrides;
  std::uint64_t seed = 1;
  std::optional<int> steps;
  std::string out;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

void AddCommonOptions(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("--config", o.config_path, "TOML configuration file (see `fwuav config --list`)")
      ->check(CLI::ExistingFile);
  cmd.add_option(
         "--set", o.overrides,
         "Override one parameter, KEY=VALUE (repeatable), e.g. --set channel.bandwidth_hz=10e6")
      ->allow_extra_args(false);
  cmd.add_option("--seed", o.seed, "Seed of every random draw of the run")->capture_default_str();
  cmd.add_option("--steps", o.steps, "Timesteps T per episode (flight.steps)")
      ->check(CLI::Range(1, 1000000));
  cmd.add_option("--out", o.out, "Output folder (created if missing)")->required();
  cmd.add_option("--threads", o.threads, "Worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
}

// The --set overrides, with --steps as flight.steps last.
std::vector<std::string> Overrides(const CommonOptions& o) {
  std::vector<std::string> overrides = o.overrides;
  if (o.steps) overrides.push_back("flight.steps=" + std::to_string(*o.steps));
  return overrides;
}

Config BuildConfig(const CommonOptions& o) { return LoadConfig(o.config_path, Overrides(o)); }

// Progress on stderr, only when it is a terminal.
class Progress {
 public:
  explicit Progress(std::string label)
      : label_(std::move(label)),
        enabled_(::isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()) {}
  void operator()(int done, int total) const {
    if (!enabled_) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done > 0 ? s / done * (total - done) : 0.0;
    std::fprintf(stderr, "\r%s: %d/%d episodes (%3.0f %%), %.0f s elapsed, ETA %.0f s   ",
                 label_.c_str(), done, total, 100.0 * done / total, s, eta);
    if (done == total) std::fputc('\n', stderr);
  }

 private:
  std::string label_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
};

// ---- simulate ----------------------------------------------------------------------------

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

// The run configuration of a command that flies a trained fleet: the checkpoint's own
// configuration (its network must match the weights), under the user's --config/--set/--steps.
Config EvaluationConfig(const CommonOptions& o, const Checkpoint& checkpoint) {
  if (o.config_path) {
    Config c = BuildConfig(o);
    c.ddqn = checkpoint.config.ddqn;
    return c;
  }
  return ApplyOverrides(checkpoint.config, Overrides(o));
}

Checkpoint LoadCheckpointOrUsage(const std::string& path) {
  try {
    return LoadCheckpoint(path);
  } catch (const FormatError& e) {
    throw UsageError(std::string("--checkpoint = '") + path + "': " + e.what());
  }
}

int RunSimulateCommand(const SimulateOptions& o, const CLI::App& cmd) {
  std::optional<Checkpoint> checkpoint;
  if (o.checkpoint) checkpoint = LoadCheckpointOrUsage(*o.checkpoint);
  Config config = checkpoint ? EvaluationConfig(o.common, *checkpoint) : BuildConfig(o.common);
  std::vector<std::string> strategies;
  if (o.strategy == "all") {
    strategies = HeuristicNames();
    if (checkpoint) strategies.insert(strategies.begin(), "ddqn");
    if (o.oracle_trials > 0) strategies.push_back("oracle");
  } else if (MakeHeuristic(o.strategy, config.flight) || o.strategy == "oracle") {
    strategies = {o.strategy};
  } else if (o.strategy == "ddqn") {
    if (!checkpoint)
      throw UsageError("--strategy = 'ddqn': needs --checkpoint FILE_OR_TRAIN_FOLDER");
    strategies = {"ddqn"};
  } else {
    throw UsageError(
        "--strategy = '" + o.strategy +
        "': expected one of ddqn, min-radius, hover, random-walk, energy-saving, oracle, all");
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
  if (o.strategy != "oracle") request.oracle_trials = o.oracle_trials;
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
  const Progress progress(cmd.get_name());
  request.progress = std::cref(progress);

  // All input is valid: from here on failures are exit 1.
  const SimulateResult result = RunSimulate(config, request);
  EnsureDirectory(o.common.out);
  nlohmann::json run = {{"strategies", strategies},
                        {"uavs", request.uavs},
                        {"episodes", o.episodes},
                        {"scenario", o.scenario ? *o.scenario : ""},
                        {"checkpoint", o.checkpoint ? *o.checkpoint : ""},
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

// ---- train --------------------------------------------------------------------------------

struct TrainOptions {
  CommonOptions common;
  int uavs = 10;
  int episodes = 500;
  int checkpoint_every = 10;
  bool resume = false;
};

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
    const double s = progress.ElapsedSeconds();
    progress.Report(done, total,
                    "train: episode %d/%d  epsilon %.4f  ddqn norm EE (last 10) %.4f  "
                    "%.0f s elapsed, ETA %.0f s",
                    done, total, epsilon, recent, s, s / std::max(1, done) * (total - done));
  };
  nlohmann::json run = {{"uavs", o.uavs},
                        {"episodes", o.episodes},
                        {"checkpoint_every", o.checkpoint_every},
                        {"threads", o.common.threads}};
  request.config_json = RunConfigJson(config, "train", o.common.seed, run).dump(2) + "\n";
  const std::string ckpt = RunTrain(config, request);
  std::cout << "wrote " << o.common.out << "/training.csv, " << ckpt << "\n";
  return 0;
}

// ---- plot / report --------------------------------------------------------------------------

// The figure script: beside the sources this binary was built from, or FWUAV_PLOT_SCRIPT.
std::string PlotScript() {
  if (const char* env = std::getenv("FWUAV_PLOT_SCRIPT")) return env;
  return std::string(FWUAV_SOURCE_DIR) + "/scripts/fwuav_plot.py";
}

int RunPlotCommand(const std::string& dir, const std::optional<std::string>& out, bool report) {
  const std::string script = PlotScript();
  if (!std::filesystem::exists(script)) {
    throw std::runtime_error("the figure script " + script + " is missing (set FWUAV_PLOT_SCRIPT)");
  }
  // Debian's python3 has Debian's matplotlib; a python3 earlier in PATH (pyenv, venv) may not.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> args = {python, script, dir};
  if (out) args.insert(args.end(), {"--out", *out});
  if (report) args.push_back("--report");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  ::execvp(argv[0], argv.data());
  throw std::runtime_error("cannot run " + python + ": " + std::strerror(errno));
}

// ---- config --------------------------------------------------------------------------------

struct ConfigOptions {
  std::optional<std::string> config_path;
  std::vector<std::string> overrides;
  bool list = false;
};

int RunConfigCommand(const ConfigOptions& o) {
  if (o.list) {
    std::cout << ConfigReference();
    return 0;
  }
  std::cout << ConfigToToml(LoadConfig(o.config_path, o.overrides));
  return 0;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "fwuav: fixed-wing UAV cellular access points, simulated and flown by "
      "multi-agent Dueling DQN for energy efficiency.",
      "fwuav"};
  app.set_version_flag("--version", FWUAV_VERSION);
  app.require_subcommand(1);

  SimulateOptions sim;
  CLI::App* simulate = app.add_subcommand(
      "simulate",
      "Run flight strategies on random trials (or one scenario file) and compare "
      "them, normalised to the min-radius orbit on each trial");
  simulate
      ->add_option(
          "--strategy", sim.strategy,
          "min-radius, hover, random-walk, energy-saving, oracle, ddqn (with --checkpoint), or all "
          "(every heuristic, plus ddqn with --checkpoint, plus oracle with --oracle-trials)")
      ->required();
  simulate->add_option("--uavs", sim.uavs, "Fleet size U")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  simulate->add_option("--episodes", sim.episodes, "Trials (episodes) to run")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  simulate->add_option("--scenario", sim.scenario, "Scenario JSON file: one given trial (SPEC §10)")
      ->check(CLI::ExistingFile);
  simulate->add_flag("--log-steps", sim.log_steps,
                     "Also write steps.csv (always on with --scenario)");
  AddCommonOptions(*simulate, sim.common);

  simulate
      ->add_option("--oracle-trials", sim.oracle_trials,
                   "With --strategy all: also run the oracle (upper reference for static orbits; "
                   "slow) on the first K episodes")
      ->check(CLI::Range(0, 100000000));
  simulate->add_option(
      "--checkpoint", sim.checkpoint,
      "Checkpoint file or train folder, for --strategy ddqn (or all, which adds ddqn)");

  TrainOptions tr;
  CLI::App* train = app.add_subcommand(
      "train",
      "Train the multi-agent Dueling DQN: each episode a fresh trial; ddqn (with "
      "exploration) and every heuristic on it, normalised to min-radius, into training.csv");
  train->add_option("--uavs", tr.uavs, "Fleet size U")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  train->add_option("--episodes", tr.episodes, "Training episodes (total, also when resuming)")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  train->add_option("--checkpoint-every", tr.checkpoint_every, "Episodes between checkpoints")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  train->add_flag("--resume", tr.resume, "Continue the interrupted run in --out");
  AddCommonOptions(*train, tr.common);

  SimulateOptions ev;
  CLI::App* evaluate = app.add_subcommand(
      "evaluate",
      "Evaluate a trained fleet greedily (epsilon = 0, no learning) beside every "
      "heuristic on fresh trials");
  evaluate
      ->add_option("--checkpoint", ev.checkpoint, "Checkpoint file or train folder (its latest)")
      ->required();
  evaluate->add_option("--uavs", ev.uavs, "Fleet size U (must be the checkpoint's)")
      ->check(CLI::Range(1, 10000));
  evaluate->add_option("--episodes", ev.episodes, "Fresh trials to evaluate on")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  evaluate->add_flag("--log-steps", ev.log_steps, "Also write steps.csv");
  evaluate
      ->add_option("--oracle-trials", ev.oracle_trials,
                   "Also run the oracle (slow) on the first K episodes")
      ->check(CLI::Range(0, 100000000));
  AddCommonOptions(*evaluate, ev.common);

  SweepCommandOptions sw;
  CLI::App* sweep = AddSweepCommand(app, sw);

  std::string plot_dir;
  std::optional<std::string> plot_out;
  bool plot_report = false;
  CLI::App* plot = app.add_subcommand(
      "plot",
      "The paper's figures (Figs. 2-6, PNG and PDF) from a sweep, train or evaluation folder");
  plot->add_option("DIR", plot_dir, "Sweep, train or evaluation folder")->required();
  plot->add_option("--out", plot_out, "Figure folder (default DIR/figures)");
  plot->add_flag("--report", plot_report,
                 "Also write DIR/report.md (figures, tables, claims check)");
  CLI::App* report = app.add_subcommand(
      "report",
      "Figures plus DIR/report.md: configuration, sweep table, check of the paper's claims");
  report->add_option("DIR", plot_dir, "Sweep, train or evaluation folder")->required();
  report->add_option("--out", plot_out, "Figure folder (default DIR/figures)");

  ConfigOptions cfg;
  CLI::App* config = app.add_subcommand(
      "config", "Print the configuration a run would use, as an editable TOML file");
  config->add_option("--config", cfg.config_path, "TOML configuration file")
      ->check(CLI::ExistingFile);
  config->add_option("--set", cfg.overrides, "Override one parameter, KEY=VALUE (repeatable)");
  config->add_flag("--list", cfg.list, "List every parameter with its type, default and unit");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "fwuav: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    if (*simulate) return RunSimulateCommand(sim, *simulate);
    if (*train) return RunTrainCommand(tr);
    if (*sweep) return RunSweepCommand(sw);
    if (*plot) return RunPlotCommand(plot_dir, plot_out, plot_report);
    if (*report) return RunPlotCommand(plot_dir, plot_out, true);
    if (*evaluate) {
      ev.strategy = "all";
      return RunSimulateCommand(ev, *evaluate);
    }
    if (*config) return RunConfigCommand(cfg);
  } catch (const InputError& e) {  // ConfigError, ScenarioError, FormatError, UsageError
    std::cerr << "fwuav: " << e.what() << "\n";
    return 2;
  } catch (const std::logic_error& e) {  // a broken invariant: a bug, not the user's input
    std::cerr << "fwuav: internal error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fwuav: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}

}  // namespace
}  // namespace fwuav

int main(int argc, char** argv) { return fwuav::Main(argc, argv); }
