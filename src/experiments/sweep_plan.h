#ifndef FWUAV_EXPERIMENTS_SWEEP_PLAN_H_
#define FWUAV_EXPERIMENTS_SWEEP_PLAN_H_

// The plan of a sweep (see sweep.h): its parameters (from the options and a config file's
// [sweep] table), the --uavs spec, its jobs and their seeds, and which rank runs each job.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/config.h"
#include "util/rng.h"

namespace fwuav {

// Streams of the sweep's seed derivation (beyond sim/rng.h's RngStream values).
inline constexpr RngStream kSweepSeedStream = static_cast<RngStream>(0x5357'4545'5001ULL);
inline constexpr RngStream kSweepEvalStream = static_cast<RngStream>(0x5357'4545'5002ULL);

// The strategies in sweep.csv order: the learners' names, the heuristics, then (with oracle
// trials) the oracles.
std::vector<std::string> SweepStrategies(const std::vector<std::string>& learner_names,
                                         bool oracles);

// The parameters that determine a sweep's results (with the Config): compared on resume.
struct SweepParams {
  std::vector<int> uavs = {2, 4, 6, 8, 10, 12, 14, 16, 18, 20};  // fleet sizes, ascending
  int train_episodes = 500;
  int eval_episodes = 400;
  int seeds = 1;               // training seeds per fleet size
  std::uint64_t seed = 1;      // S
  int log_steps_uavs = 6;      // write steps.csv for this U's evaluation (0: none)
  int log_steps_episodes = 1;  // ... for its first this many evaluation episodes
  int oracle_trials = 0;       // evaluate the oracle on the first this many trials (0: none)
  // The learners trained and evaluated at every (U, seed): "ddqn" is the sweep's configuration
  // itself; any other entry is a preset name or a TOML file whose [ddqn] table is laid over it
  // (OverlayTable), e.g. "improved" (configs/improved.toml). Names (ddqn.name) must differ.
  std::vector<std::string> learners = {"ddqn"};
};

// One learner of a sweep: its entry in SweepParams::learners and its configuration (the sweep's,
// with the entry's [ddqn] table laid over it).
struct SweepLearner {
  std::string spec;
  Config config;
  const std::string& name() const { return config.ddqn.name; }
};

// Loads every entry of params.learners over `base`. Throws InputError for an unknown preset
// or unreadable file, ConfigError for a bad [ddqn] table or any other table, InputError if two
// learners share a name.
std::vector<SweepLearner> SweepLearners(const Config& base, const SweepParams& params);

// One (U, seed index, learner) job.
struct SweepJob {
  int uavs = 0;
  int seed_index = 0;
  int learner = 0;  // index into the sweep's learners
  std::string learner_name = "ddqn";
  std::uint64_t train_seed = 0;
  std::uint64_t eval_seed = 0;
  std::string dir;  // DIR/uNN or DIR/uNN/seedK; DIR/uNN/NAME[/seedK] for learners after the first
};

// How a sweep runs (not part of its results).
struct SweepRunOptions {
  std::string out;            // DIR
  int threads = 1;            // per job: agents in parallel in training, episodes in evaluation
  int checkpoint_every = 10;  // training episodes between checkpoints
  std::string command;        // the command line, written to config.json
  nlohmann::json extra;       // more run metadata for DIR/config.json (not compared)
  // One line of progress (no trailing newline). Job starts and ends, evaluation.
  std::function<void(const std::string& line)> log;
  // Training progress of the current job, as TrainRequest::progress, prefixed by the job.
  std::function<void(const SweepJob& job, int done, int total, double epsilon, double recent)>
      train_progress;
  // Evaluation progress of the current job (episodes done of total), as
  // SimulateRequest::progress; the oracle's trials make it slow.
  std::function<void(const SweepJob& job, int done, int total)> eval_progress;
};

// Parses a fleet-size spec: `START:STOP:STEP` (STOP included), `START:STOP` (step 1), or a
// comma list `2,4,6` (any order, sorted). Sizes must be in [1, 10000] and distinct. Throws
// InputError naming the spec, e.g. "--uavs = '4:2': STOP 2 is below START 4".
std::vector<int> ParseUavsSpec(std::string_view spec);

std::uint64_t SweepTrainSeed(std::uint64_t seed, int seed_index);
std::uint64_t SweepEvalSeed(std::uint64_t train_seed);

// Every job of the sweep, largest fleet first (then seed index, then learner ascending), for
// learners of these names (SweepLearner::name, in params.learners order).
std::vector<SweepJob> SweepJobs(const SweepParams& params, const std::string& out,
                                const std::vector<std::string>& learner_names = {"ddqn"});

// The rank that runs each job (same order as `jobs`): longest-processing-time-first over the
// estimated cost U^2 x (train + eval episodes); ties go to the lowest rank. Deterministic.
std::vector<int> AssignSweepJobs(const std::vector<SweepJob>& jobs, const SweepParams& params,
                                 int ranks);

// A sweep config file: an ordinary config TOML file (LoadConfig) that may also hold a [sweep]
// table with uavs (array or spec string), train_episodes, eval_episodes, seeds, seed,
// log_steps_uavs, log_steps_episodes, oracle_trials, learners (an array of strings). Unset
// members are nullopt.
struct SweepFileParams {
  std::optional<std::vector<int>> uavs;
  std::optional<int> train_episodes, eval_episodes, seeds, log_steps_uavs, log_steps_episodes,
      oracle_trials;
  std::optional<std::uint64_t> seed;
  std::optional<std::vector<std::string>> learners;
};
struct SweepConfigFile {
  SweepFileParams sweep;
  Config config;
};

// Parses `toml_text` (named `source` in messages, e.g. the file name), takes its [sweep] table
// out and builds the Config from the rest as LoadConfig(file, overrides) would. Throws
// ConfigError naming source:line:col and the key for any bad value or unknown key.
SweepConfigFile LoadSweepConfig(std::string_view toml_text, const std::string& source,
                                const std::vector<std::string>& overrides);

}  // namespace fwuav

#endif  // FWUAV_EXPERIMENTS_SWEEP_PLAN_H_
