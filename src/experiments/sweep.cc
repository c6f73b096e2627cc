#include "experiments/sweep.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "agents/oracle_transit.h"
#include "experiments/output.h"
#include "experiments/simulate.h"
#include "experiments/train.h"
#include "util/errors.h"
#include "util/files.h"
#include "util/machine.h"

namespace fwuav {
namespace {

namespace fs = std::filesystem;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string Fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

}  // namespace

void RunSweepJob(const Config& learner_config, const SweepJob& job,
                 const SweepRunOptions& options) {
  const SweepParams& params = learner_config.sweep;
  Config config = learner_config;
  config.sweep = SweepParams{};  // as `fwuav train` runs (sweep.h)
  EnsureDirectory(job.dir);
  // The job's own config.json, as `fwuav train` writes it, plus how it was evaluated.
  const nlohmann::json j = RunConfigJson(config, "sweep", job.train_seed,
                                         {{"uavs", job.uavs},
                                          {"episodes", params.train_episodes},
                                          {"eval_episodes", params.eval_episodes},
                                          {"eval_seed", job.eval_seed},
                                          {"sweep_seed", params.seed},
                                          {"seed_index", job.seed_index},
                                          {"world", params.world},
                                          {"checkpoint_every", options.checkpoint_every},
                                          {"threads", options.threads}});
  WriteFileAtomic((fs::path(job.dir) / "config.json").string(), j.dump(2) + "\n");

  TrainRequest train;
  train.uavs = job.uavs;
  train.episodes = params.train_episodes;
  train.seed = job.train_seed;
  train.out = job.dir;
  train.checkpoint_every = options.checkpoint_every;
  train.resume = true;  // continues a partial run; starts afresh if there is no checkpoint
  train.threads = options.threads;
  if (options.train_progress) {
    train.progress = [&](int done, int total, double epsilon, double recent) {
      options.train_progress(job, done, total, epsilon, recent);
    };
  }
  const auto train_start = std::chrono::steady_clock::now();
  const fs::path checkpoint_file = fs::path(job.dir) / kCheckpointFile;
  const int resumed_from = fs::exists(checkpoint_file) ? LoadCheckpoint(job.dir).episodes_done : 0;
  RunTrain(config, train);
  const double train_s = Seconds(train_start);

  const auto eval_start = std::chrono::steady_clock::now();
  const Checkpoint checkpoint = LoadCheckpoint(job.dir);
  SimulateRequest eval;
  // The first learner's job evaluates the heuristics (and oracles) beside it; every other
  // learner's job only itself, on the same trials.
  eval.strategies = job.learner == 0 ? SweepStrategies({job.learner_name}, params.oracle_trials > 0)
                                     : std::vector<std::string>{job.learner_name};
  eval.oracle_trials = job.learner == 0 ? params.oracle_trials : 0;
  eval.uavs = job.uavs;
  eval.episodes = params.eval_episodes;
  eval.seed = job.eval_seed;
  eval.threads = options.threads;
  eval.make_policy = CheckpointPolicyFactory(checkpoint, config);
  if (options.eval_progress) {
    eval.progress = [&](int done, int total) { options.eval_progress(job, done, total); };
  }
  const SimulateResult result = RunSimulate(config, eval);
  eval.progress = nullptr;  // not for the steps.csv pass below
  if (job.uavs == params.log_steps_uavs && params.log_steps_episodes > 0) {
    // The first episodes again with every step logged: the same trials, hence the same rows.
    SimulateRequest logged = eval;
    logged.episodes = std::min(params.log_steps_episodes, params.eval_episodes);
    logged.log_steps = true;
    const SimulateResult steps = RunSimulate(config, logged);
    WriteFileAtomic((fs::path(job.dir) / "steps.csv").string(), StepsCsv(steps.steps));
  }
  // What this job cost on this machine (not part of its results; not compared on resume). After
  // an interruption the training figures cover the episodes trained in this run only.
  const int trained_here = params.train_episodes - resumed_from;
  const nlohmann::json timing = {
      {"cpu", CpuModel()},
      {"threads", options.threads},
      {"train_episodes_run", trained_here},
      {"resumed_from_episode", resumed_from},
      {"train_s", train_s},
      {"train_s_per_episode", trained_here > 0 ? train_s / trained_here : 0.0},
      {"eval_s", Seconds(eval_start)},
      {"eval_episodes", params.eval_episodes},
      {"peak_rss_kib", PeakRssKib()}};
  WriteFileAtomic((fs::path(job.dir) / "timing.json").string(), timing.dump(2) + "\n");
  // Last: its presence marks the job done.
  WriteFileAtomic((fs::path(job.dir) / "episodes.csv").string(), EpisodesCsv(result.episodes));
}

std::string RunSweep(const Config& config, const SweepRunOptions& options, Communicator& comm) {
  const SweepParams& params = config.sweep;
  const auto start = std::chrono::steady_clock::now();
  const int rank = comm.rank();
  const std::string prefix =
      comm.size() > 1 ? "[rank " + std::to_string(rank) + "/" + std::to_string(comm.size()) + "] "
                      : "";
  const auto log = [&](const std::string& line) {
    if (options.log) options.log(prefix + line);
  };
  const std::vector<SweepLearner> learners = SweepLearners(config);
  std::vector<std::string> learner_names;
  for (const SweepLearner& l : learners) learner_names.push_back(l.name());
  const std::vector<SweepJob> jobs = SweepJobs(params, options.out, learner_names);
  const std::vector<int> rank_of = AssignSweepJobs(jobs, params, comm.size());
  const nlohmann::json wanted = SweepConfigJson(config, options, learners);
  const std::string config_path = (fs::path(options.out) / "config.json").string();

  // Runs `step` on this rank, then agrees with every rank on the worst outcome: 0 ok, 2 bad
  // input (InputError), 1 other failure. Every rank throws if any rank failed.
  const auto collectively = [&](const std::function<void()>& step) {
    int status = 0;
    std::exception_ptr failure;
    try {
      step();
    } catch (const InputError&) {
      status = 2;
      failure = std::current_exception();
    } catch (...) {
      status = 1;
      failure = std::current_exception();
    }
    const int worst = comm.AllMax(status);
    if (failure) std::rethrow_exception(failure);
    if (worst == 2) throw InputError("sweep: another rank refused the input (see its message)");
    if (worst != 0)
      throw std::runtime_error(
          "sweep: a job failed on another rank (see its message); rerun to resume");
  };

  // 1. The same sweep as the one already in DIR, if any; rank 0 holds DIR's lock throughout.
  std::optional<DirectoryLock> lock;
  collectively([&] {
    if (fs::exists(config_path)) {
      nlohmann::json existing;
      try {
        existing = nlohmann::json::parse(ReadFile(config_path));
      } catch (const nlohmann::json::exception& e) {
        throw InputError("--out = '" + options.out + "': " + config_path +
                         " is not a sweep's config.json: " + e.what());
      }
      CheckSameSweep(existing, wanted, options.out);
    }
    if (rank == 0) lock.emplace(options.out);
  });
  // 2. config.json, then this rank's jobs, largest first.
  collectively([&] {
    if (rank == 0) WriteFileAtomic(config_path, wanted.dump(2) + "\n");
    const int total = static_cast<int>(jobs.size());
    for (int i = 0; i < total; ++i) {
      if (rank_of[i] != rank) continue;
      const SweepJob& job = jobs[i];
      const std::string name = "job " + std::to_string(i + 1) + "/" + std::to_string(total) +
                               " U=" + std::to_string(job.uavs) + " seed " +
                               std::to_string(job.seed_index) +
                               (learners.size() > 1 ? " " + job.learner_name : std::string());
      if (SweepJobDone(job)) {
        log("sweep: " + name + ": already done (" + job.dir + "/episodes.csv)");
        continue;
      }
      const auto job_start = std::chrono::steady_clock::now();
      log("sweep: " + name + " (train seed " + std::to_string(job.train_seed) + "): training " +
          std::to_string(params.train_episodes) + " episodes, then evaluating " +
          std::to_string(params.eval_episodes) + " in " + job.dir + "; " +
          Fixed(Seconds(start), 0) + " s elapsed");
      RunSweepJob(learners[job.learner].config, job, options);
      log("sweep: " + name + ": done in " + Fixed(Seconds(job_start), 1) + " s; " +
          Fixed(Seconds(start), 0) + " s elapsed");
    }
  });
  // 3. sweep.csv from every job's episodes.csv.
  std::string csv;
  collectively([&] {
    csv = SweepCsv(params, jobs);
    if (rank == 0) WriteFileAtomic((fs::path(options.out) / "sweep.csv").string(), csv);
  });
  if (rank == 0) {
    log("sweep: wrote " + options.out + "/sweep.csv (" + std::to_string(jobs.size()) +
        " jobs) in " + Fixed(Seconds(start), 0) + " s");
  }
  return csv;
}

}  // namespace fwuav
