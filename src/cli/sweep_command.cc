#include "cli/sweep_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/common_options.h"
#include "cli/progress_line.h"
#include "config/config.h"
#include "experiments/distributed.h"
#include "experiments/sweep.h"
#include "util/errors.h"
#include "util/files.h"
#include "util/text.h"

namespace fwuav {
namespace {

std::string ReadConfigFile(const std::string& path) {
  try {
    return ReadFile(path);
  } catch (const ReadError& e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
}

// An option's value in --set syntax.
std::string ToText(const std::string& s) { return s; }
template <typename T>
std::string ToText(T n) {
  return std::to_string(n);
}

// The sweep.csv rows as the table printed at the end.
std::string SweepTable(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%5s  %-14s %8s  %-17s  %-17s  %-17s\n", "U", "strategy",
                "episodes", "norm EE", "norm throughput", "norm energy");
  out += buf;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string s; std::getline(fields, s, ',');) f.push_back(s);
    if (f.size() != 9) continue;
    std::snprintf(buf, sizeof buf,
                  "%5s  %-14s %8s  %7.4f ± %-7.4f  %7.4f ± %-7.4f  %7.4f ± %-7.4f\n", f[0].c_str(),
                  f[1].c_str(), f[2].c_str(), std::stod(f[3]), std::stod(f[4]), std::stod(f[5]),
                  std::stod(f[6]), std::stod(f[7]), std::stod(f[8]));
    out += buf;
  }
  out += "(mean ± 95 % CI over the evaluation episodes of every seed; normalised to min-radius)\n";
  return out;
}

// "[preset's, else DEFAULT]" for the option of sweep.NAME, with the registry's default (lists
// without their brackets).
std::string PresetOrDefault(const std::string& name) {
  std::string value = GetConfigValue(Config{}, "sweep." + name);
  if (value.size() >= 2 && value.front() == '[' && value.back() == ']') {
    value = value.substr(1, value.size() - 2);
  }
  return " [preset's, else " + value + "]";
}

}  // namespace

CLI::App* AddSweepCommand(CLI::App& app, SweepCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "The fleet sweep of model.md §8 (paper Figs. 4-6): for each fleet size (and seed) train the "
      "ddqn, then evaluate it greedily beside every heuristic on fresh trials; DIR/sweep.csv "
      "holds mean and 95 % CI per fleet size and strategy. Resumes an interrupted sweep in DIR. "
      "Under `mpirun -np P` the jobs are spread over the ranks (build with FWUAV_WITH_MPI).");
  CLI::Option* preset =
      cmd->add_option("--preset", o.preset,
                      "paper (model.md §8 exactly: every key at its default, sweep.* included), "
                      "quick (scaled down to minutes; the default when none of --preset, --config, "
                      "--uavs is given) or another built-in configs/NAME.toml")
          ->check(CLI::IsMember(PresetNames()));
  cmd->add_option("--config", o.config_path,
                  "TOML configuration file; its [sweep] table (sweep.* keys, `fwuav config "
                  "--list`) holds the sweep parameters like configs/quick.toml's, which the "
                  "options below override (instead of --preset)")
      ->check(CLI::ExistingFile)
      ->excludes(preset);
  cmd->add_option("--set", o.overrides,
                  "Override one parameter, KEY=VALUE (repeatable), e.g. --set ddqn.batch_size=256 "
                  "or --set sweep.train_episodes=50")
      ->allow_extra_args(false);
  // Each sweep option overrides its sweep.* key (after --set); the help's default is the key's.
  cmd->add_option("--uavs", o.uavs,
                  "Fleet sizes (sweep.uavs): START:STOP[:STEP] (STOP included) or a list, e.g. "
                  "2:20:2 or 2,4,6" +
                      PresetOrDefault("uavs"));
  AddIntegerOption(*cmd, "--train-episodes", o.train_episodes,
                   "Training episodes per fleet size and seed (sweep.train_episodes)" +
                       PresetOrDefault("train_episodes"),
                   1, kMaxEpisodes);
  AddIntegerOption(*cmd, "--eval-episodes", o.eval_episodes,
                   "Fresh evaluation trials per fleet size and seed (sweep.eval_episodes)" +
                       PresetOrDefault("eval_episodes"),
                   1, kMaxEpisodes);
  AddIntegerOption<std::uint64_t>(*cmd, "--seed", o.seed,
                                  "Sweep seed S (sweep.seed); seed k of a fleet size trains with S "
                                  "for k = 0, DeriveSeed(S, sweep, k) otherwise" +
                                      PresetOrDefault("seed"),
                                  0, std::numeric_limits<std::uint64_t>::max());
  AddIntegerOption(*cmd, "--seeds", o.seeds,
                   "Training seeds per fleet size K (sweep.seeds); the CIs then cover training "
                   "randomness (folders uNN/seedK)" +
                       PresetOrDefault("seeds"),
                   1, kMaxSweepSeeds);
  AddIntegerOption(*cmd, "--steps", o.steps, "Timesteps T per episode (flight.steps)", 1,
                   kMaxSteps);
  AddIntegerOption(*cmd, "--log-steps-uavs", o.log_steps_uavs,
                   "Also write steps.csv (Fig. 2) for this fleet size's evaluation; 0: none "
                   "(sweep.log_steps_uavs)" +
                       PresetOrDefault("log_steps_uavs"),
                   0, kMaxUavs);
  AddIntegerOption(*cmd, "--log-steps-episodes", o.log_steps_episodes,
                   "Evaluation episodes logged in steps.csv (sweep.log_steps_episodes)" +
                       PresetOrDefault("log_steps_episodes"),
                   0, kMaxEpisodes);
  AddIntegerOption(*cmd, "--oracle-trials", o.oracle_trials,
                   "Also evaluate both oracles (the best static orbits found; slow) on the "
                   "first K evaluation trials of each job (sweep.oracle_trials)" +
                       PresetOrDefault("oracle_trials"),
                   0, kMaxEpisodes);
  cmd->add_option("--learners", o.learners,
                  "Learners to train and evaluate at every fleet size (sweep.learners), a comma "
                  "list: ddqn (this configuration's), a preset name (e.g. improved) or a TOML "
                  "file, whose [ddqn] table is laid over this configuration; the first also "
                  "evaluates the heuristics, the others go to uNN/NAME/" +
                      PresetOrDefault("learners"));
  cmd->add_option("--world", o.world, WorldHelp() + " (sweep.world) [preset's, else none]");
  AddIntegerOption(*cmd, "--threads", o.threads,
                   "Worker threads per job (results do not depend on it); 0: the node's cores "
                   "divided by its MPI ranks",
                   0, 256)
      ->capture_default_str();
  AddIntegerOption(*cmd, "--checkpoint-every", o.checkpoint_every,
                   "Training episodes between checkpoints (how much an interruption loses)", 1,
                   kMaxEpisodes)
      ->capture_default_str();
  cmd->add_option("--out", o.out, "Output folder of the sweep (created if missing)")->required();
  return cmd;
}

int RunSweepCommand(const SweepCommandOptions& o) {
  // 1. Configuration: defaults (the sweep.* keys: model.md §8's protocol) <- the preset or
  // --config file (with its [sweep] table) <- --set <- --steps <- the sweep options.
  std::optional<std::string> preset = o.preset;
  if (!preset && !o.config_path && !o.uavs) preset = "quick";
  std::string text, source;
  if (preset) {
    const std::optional<std::string_view> t = PresetText(*preset);
    if (!t) throw InputError("--preset = '" + *preset + "': not a built-in preset");
    text = std::string(*t);
    source = "configs/" + *preset + ".toml";
  } else if (o.config_path) {
    text = ReadConfigFile(*o.config_path);
    source = *o.config_path;
  }
  std::vector<std::string> overrides = o.overrides;  // as config.json records them
  if (o.steps) overrides.push_back("flight.steps=" + std::to_string(*o.steps));
  std::vector<std::string> with_options = overrides;
  const auto option = [&](const char* name, const auto& value) {
    if (value) with_options.push_back(std::string("sweep.") + name + "=" + ToText(*value));
  };
  if (o.uavs) ParseUavsSpec(*o.uavs);  // refused as --uavs, not as sweep.uavs
  option("uavs", o.uavs);
  option("train_episodes", o.train_episodes);
  option("eval_episodes", o.eval_episodes);
  option("seeds", o.seeds);
  option("seed", o.seed);
  option("log_steps_uavs", o.log_steps_uavs);
  option("log_steps_episodes", o.log_steps_episodes);
  option("oracle_trials", o.oracle_trials);
  if (o.learners) {
    std::string names;
    for (std::string_view l : Split(*o.learners, ',')) {
      if (Trim(l).empty()) throw UsageError("--learners = '" + *o.learners + "': an empty entry");
      names += (names.empty() ? "" : ",") + std::string(Trim(l));
    }
    option("learners", std::optional<std::string>(names));
  }
  if (o.world && !IsWorld(*o.world)) {
    std::string names;
    for (const std::string& n : WorldNames()) names += (names.empty() ? "" : ", ") + n;
    throw UsageError("--world = '" + *o.world + "': unknown world; expected one of " + names +
                     " (configs/worlds/NAME.toml) or a FILE.toml");
  }
  option("world", o.world);
  const Config config = LoadConfigText(text, source, with_options);
  const SweepParams& params = config.sweep;

  // 2. The ranks (MPI when launched by mpirun), and how this one runs its jobs.
  const std::unique_ptr<Communicator> comm = MakeCommunicator();
  SweepRunOptions run;
  run.out = o.out;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.threads = o.threads > 0 ? o.threads : std::max(1, cores / std::max(1, comm->local_size()));
  run.checkpoint_every = o.checkpoint_every;
  run.extra = {{"preset", preset ? *preset : ""},
               {"config_file", o.config_path ? *o.config_path : ""},
               {"overrides", overrides},
               {"ranks", comm->size()}};
  run.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const ProgressLine progress(::isatty(STDERR_FILENO) == 1 && comm->size() == 1);
  run.train_progress = [progress](const SweepJob& job, int done, int total, double epsilon,
                                  double recent) {
    progress.Report(done, total,
                    "  U=%d seed %d train: episode %d/%d  epsilon %.4f  %s norm EE (last 10) "
                    "%.4f  %.0f s elapsed",
                    job.uavs, job.seed_index, done, total, epsilon, job.learner_name.c_str(),
                    recent, progress.ElapsedSeconds());
  };
  const int oracle_trials = std::min(params.oracle_trials, params.eval_episodes);
  const std::string oracle =
      oracle_trials > 0 ? " (oracle on the first " + std::to_string(oracle_trials) + ")" : "";
  run.eval_progress = [progress, oracle, last = -1](const SweepJob& job, int done,
                                                    int total) mutable {
    if (done == last) return;  // RunSimulate's final call may repeat the last count
    last = done;
    progress.Report(done, total, "  U=%d seed %d evaluate: episode %d/%d%s  %.0f s elapsed",
                    job.uavs, job.seed_index, done, total, oracle.c_str(),
                    progress.ElapsedSeconds());
  };

  const std::string csv = RunSweep(config, run, *comm);
  if (comm->rank() == 0) {
    std::cout << SweepTable(csv);
    std::cout << "wrote " << o.out << "/sweep.csv, config.json and one folder per fleet size\n";
  }
  return 0;
}

}  // namespace fwuav
