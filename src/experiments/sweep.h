#ifndef FWUAV_EXPERIMENTS_SWEEP_H_
#define FWUAV_EXPERIMENTS_SWEEP_H_

// `fwuav sweep`: the fleet sweep of SPEC §8 (paper Figs. 4-6). For every fleet size U and every
// seed index k < seeds, one job: train (as `fwuav train`) in the job's folder, then evaluate the
// greedy ddqn and every heuristic on fresh trials (as `fwuav evaluate`) into its episodes.csv;
// finally DIR/sweep.csv aggregates every job's evaluation episodes per (U, strategy).
//
// Layout of DIR:
//   config.json            the configuration and the sweep parameters (compared on resume)
//   sweep.csv              uavs,strategy,episodes,norm_ee_mean,norm_ee_ci95,...
//   u06/                   one job (seeds = 1): training.csv, checkpoint.safetensors,
//                          config.json, episodes.csv [, steps.csv]
//   u06/seed0/, u06/seed1/ the jobs of U = 6 when seeds > 1
//
// Seeds. Job (U, k) trains with seed SweepTrainSeed(S, k) (S itself for k = 0, so with one seed
// a job is exactly `fwuav train --uavs U --seed S --episodes N`) and evaluates on the trials of
// SweepEvalSeed(train seed) = DeriveSeed(train seed, kSweepEval, 0), disjoint from the training
// trials. Nothing else (rank, thread count, job order, interruptions) enters a job's results,
// so a sweep spread over MPI ranks, or resumed, writes the same files as a serial run.
//
// Resume. A job whose episodes.csv exists is done (episodes.csv is written last, atomically);
// any other job resumes its training from its checkpoint (or starts afresh) and evaluates.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/config.h"
#include "experiments/distributed.h"
#include "experiments/episode.h"
#include "util/rng.h"

namespace fwuav {

// Streams of the sweep's seed derivation (beyond sim/rng.h's RngStream values).
inline constexpr RngStream kSweepSeedStream = static_cast<RngStream>(0x5357'4545'5001ULL);
inline constexpr RngStream kSweepEvalStream = static_cast<RngStream>(0x5357'4545'5002ULL);

// Strategies in sweep.csv order.
const std::vector<std::string>& SweepStrategies();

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
};

// One (U, seed index) job.
struct SweepJob {
  int uavs = 0;
  int seed_index = 0;
  std::uint64_t train_seed = 0;
  std::uint64_t eval_seed = 0;
  std::string dir;  // DIR/uNN or DIR/uNN/seedK
};

// How a sweep runs (not part of its results).
struct SweepRunOptions {
  std::string out;            // DIR
  int threads = 1;            // per job: agents in parallel in training, episodes in evaluation
  int checkpoint_every = 10;  // training episodes between checkpoints
  std::string version;        // written to config.json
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
// std::invalid_argument naming the spec, e.g. "--uavs = '4:2': STOP 2 is below START 4".
std::vector<int> ParseUavsSpec(std::string_view spec);

std::uint64_t SweepTrainSeed(std::uint64_t seed, int seed_index);
std::uint64_t SweepEvalSeed(std::uint64_t train_seed);

// Every job of the sweep, largest fleet first (then seed index ascending).
std::vector<SweepJob> SweepJobs(const SweepParams& params, const std::string& out);

// The rank that runs each job (same order as `jobs`): longest-processing-time-first over the
// estimated cost U^2 x (train + eval episodes); ties go to the lowest rank. Deterministic.
std::vector<int> AssignSweepJobs(const std::vector<SweepJob>& jobs, const SweepParams& params,
                                 int ranks);

bool SweepJobDone(const SweepJob& job);

// Runs one job (resuming its training if interrupted) and writes its episodes.csv last.
void RunSweepJob(const Config& config, const SweepParams& params, const SweepJob& job,
                 const SweepRunOptions& options);

// DIR/config.json's content: ConfigToJson, "seed", "version", "command" = "sweep", "sweep"
// (the SweepParams) and "run" (options.extra and threads; not compared on resume).
nlohmann::json SweepConfigJson(const Config& config, const SweepParams& params,
                               const SweepRunOptions& options);

// Throws std::invalid_argument if `existing` (DIR/config.json of an earlier run) describes a
// different sweep than `wanted` (everything but "version", "run" and "command_line" compared),
// naming the first differing key and both values.
void CheckSameSweep(const nlohmann::json& existing, const nlohmann::json& wanted,
                    const std::string& out);

// sweep.csv from the episodes.csv of every job: one row per (U, strategy) over the evaluation
// episodes of all seeds, U ascending, strategies in SweepStrategies() order.
std::string SweepCsv(const SweepParams& params, const std::vector<SweepJob>& jobs);

inline constexpr const char* kSweepHeader =
    "uavs,strategy,episodes,norm_ee_mean,norm_ee_ci95,norm_throughput_mean,"
    "norm_throughput_ci95,norm_energy_mean,norm_energy_ci95";

// Reads an episodes.csv (SPEC §10) back. Throws std::runtime_error naming the file and line.
std::vector<EpisodeResult> ReadEpisodesCsv(const std::string& path);

// The whole sweep on `comm`'s ranks (every rank calls it): checks DIR/config.json against an
// earlier run (all ranks throw std::invalid_argument on a mismatch), rank 0 writes it, each rank
// runs its jobs (skipping done ones), then rank 0 writes sweep.csv once every rank is done.
// Returns sweep.csv's content (on every rank). A failure on any rank fails every rank.
std::string RunSweep(const Config& config, const SweepParams& params,
                     const SweepRunOptions& options, Communicator& comm);

// A sweep config file: an ordinary config TOML file (LoadConfig) that may also hold a [sweep]
// table with uavs (array or spec string), train_episodes, eval_episodes, seeds, seed,
// log_steps_uavs, log_steps_episodes. Unset members are nullopt.
struct SweepFileParams {
  std::optional<std::vector<int>> uavs;
  std::optional<int> train_episodes, eval_episodes, seeds, log_steps_uavs, log_steps_episodes,
      oracle_trials;
  std::optional<std::uint64_t> seed;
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

#endif  // FWUAV_EXPERIMENTS_SWEEP_H_
