#ifndef FWUAV_EXPERIMENTS_SWEEP_RESULTS_H_
#define FWUAV_EXPERIMENTS_SWEEP_RESULTS_H_

// The files of a sweep (see sweep.h) other than the jobs' own: DIR/config.json (and the check
// that a resumed sweep is the same one) and DIR/sweep.csv, aggregated from the jobs'
// episodes.csv, which are read back here.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "config/config.h"
#include "experiments/episode.h"
#include "experiments/sweep_plan.h"

namespace fwuav {

// Whether the job has finished: its episodes.csv (written last) exists.
bool SweepJobDone(const SweepJob& job);

// DIR/config.json's content: ConfigToJson, "seed" (sweep.seed), "version", "command" =
// "sweep", "sweep" (the other keys of config.sweep; with learners beyond the sweep's own,
// "learners": [{spec, name, ddqn}]: the form sweeps have always written, which resume compares)
// and "run" (options.extra and threads; not compared on resume).
nlohmann::json SweepConfigJson(const Config& config, const SweepRunOptions& options,
                               const std::vector<SweepLearner>& learners = {});

// Throws InputError if `existing` (DIR/config.json of an earlier run) describes a different
// sweep than `wanted` (everything but "version" and "run" compared), naming the first differing
// key and both values. Configuration keys absent from `existing` (written by a build without
// them) count as their defaults. A sweep may grow: `wanted` may append learners to the
// existing sweep's list (sweep.learners, absent = the sweep's own ddqn), whose jobs stay valid.
void CheckSameSweep(const nlohmann::json& existing, const nlohmann::json& wanted,
                    const std::string& out);

// sweep.csv from the episodes.csv of every job: one row per (U, strategy) over the evaluation
// episodes of all seeds, U ascending, strategies in SweepStrategies() order (the learners as
// named by the jobs).
std::string SweepCsv(const SweepParams& params, const std::vector<SweepJob>& jobs);

inline constexpr const char* kSweepHeader =
    "uavs,strategy,episodes,norm_ee_mean,norm_ee_ci95,norm_throughput_mean,"
    "norm_throughput_ci95,norm_energy_mean,norm_energy_ci95";

// Reads an episodes.csv (model.md §10) back. Throws std::runtime_error naming the file and line.
std::vector<EpisodeResult> ReadEpisodesCsv(const std::string& path);

}  // namespace fwuav

#endif  // FWUAV_EXPERIMENTS_SWEEP_RESULTS_H_
