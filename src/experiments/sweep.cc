#include "experiments/sweep.h"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "agents/heuristics.h"
#include "experiments/output.h"
#include "experiments/simulate.h"
#include "experiments/stats.h"
#include "experiments/train.h"
#include "util/errors.h"
#include "util/files.h"
#include "util/text.h"

namespace fwuav {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxUavs = 10000;
constexpr int kMaxSeeds = 1000;

[[noreturn]] void BadUavs(const std::string& label, std::string_view spec, const std::string& why) {
  throw InputError(label + " = '" + std::string(spec) + "': " + why);
}

// Checks a list of fleet sizes (range, distinct) and sorts it.
std::vector<int> CheckedUavs(std::vector<long long> values, const std::string& label,
                             std::string_view spec) {
  if (values.empty()) BadUavs(label, spec, "no fleet size");
  std::vector<int> out;
  std::set<long long> seen;
  for (long long u : values) {
    if (u < 1 || u > kMaxUavs) {
      BadUavs(
          label, spec,
          "fleet size " + std::to_string(u) + " is outside [1, " + std::to_string(kMaxUavs) + "]");
    }
    if (!seen.insert(u).second)
      BadUavs(label, spec, "fleet size " + std::to_string(u) + " is repeated");
    out.push_back(static_cast<int>(u));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> ParseUavs(std::string_view spec, const std::string& label) {
  const std::string_view s = Trim(spec);
  const auto number = [&](std::string_view part, const char* what) -> long long {
    const std::optional<long long> n = ParseInteger<long long>(Trim(part));
    if (!n) {
      BadUavs(label, spec,
              std::string("expected START:STOP[:STEP] or a list like 2,4,6 (") + what + " '" +
                  std::string(Trim(part)) + "' is not a whole number)");
    }
    return *n;
  };
  if (s.find(':') != std::string_view::npos) {
    const std::vector<std::string_view> parts = Split(s, ':');
    if (parts.size() > 3) BadUavs(label, spec, "expected START:STOP[:STEP]");
    const long long start = number(parts[0], "START");
    const long long stop = number(parts[1], "STOP");
    const long long step = parts.size() == 3 ? number(parts[2], "STEP") : 1;
    if (start < 1) BadUavs(label, spec, "START " + std::to_string(start) + " must be >= 1");
    if (stop < start) {
      BadUavs(label, spec,
              "STOP " + std::to_string(stop) + " is below START " + std::to_string(start));
    }
    if (step < 1) BadUavs(label, spec, "STEP " + std::to_string(step) + " must be >= 1");
    if (stop > kMaxUavs) {
      BadUavs(label, spec,
              "STOP " + std::to_string(stop) + " is above " + std::to_string(kMaxUavs));
    }
    std::vector<long long> values;
    for (long long u = start; u <= stop; u += step) values.push_back(u);
    return CheckedUavs(values, label, spec);
  }
  std::vector<long long> values;
  for (std::string_view part : Split(s, ',')) values.push_back(number(part, "fleet size"));
  return CheckedUavs(values, label, spec);
}

std::string JobName(int uavs) {
  char name[16];
  std::snprintf(name, sizeof name, "u%02d", uavs);
  return name;
}

double CsvNumber(std::string_view text, const std::string& where) {
  const std::optional<double> value = ParseDouble(text);
  if (!value) throw std::runtime_error(where + ": '" + std::string(text) + "' is not a number");
  return *value;
}

int CsvInt(std::string_view text, const std::string& where) {
  const std::optional<int> value = ParseInteger<int>(text);
  if (!value) throw std::runtime_error(where + ": '" + std::string(text) + "' is not an integer");
  return *value;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string Fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

// --- the [sweep] table of a config file ---------------------------------------------------

[[noreturn]] void FailAt(const std::string& source, const toml::source_region& region,
                         const std::string& message) {
  std::string where = source;
  if (region.begin) {
    where += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
  }
  throw ConfigError("config: " + where + ": " + message);
}

std::string TomlValueText(const toml::node& node) {
  std::ostringstream out;
  node.visit([&out](const auto& n) { out << n; });
  return out.str();
}

std::int64_t TomlInteger(const toml::node& node, const std::string& key, const std::string& source,
                         std::int64_t lo, std::int64_t hi) {
  if (!node.is_integer()) {
    FailAt(source, node.source(), key + " = " + TomlValueText(node) + ": expected an integer");
  }
  const std::int64_t v = node.as_integer()->get();
  if (v < lo || v > hi) {
    FailAt(source, node.source(),
           key + " = " + std::to_string(v) + ": must be in [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
  }
  return v;
}

SweepFileParams ParseSweepTable(const toml::table& table, const std::string& source) {
  SweepFileParams p;
  constexpr std::int64_t kMaxEpisodes = 100000000;
  for (const auto& [key_node, node] : table) {
    const std::string key(key_node.str());
    const std::string full = "sweep." + key;
    if (key == "uavs") {
      try {
        if (node.is_string()) {
          p.uavs = ParseUavs(node.as_string()->get(), full);
        } else if (const toml::array* a = node.as_array()) {
          std::vector<long long> values;
          for (const toml::node& e : *a) {
            if (!e.is_integer())
              throw InputError(full + " = " + TomlValueText(node) +
                               ": expected an array of integers");
            values.push_back(e.as_integer()->get());
          }
          p.uavs = CheckedUavs(values, full, TomlValueText(node));
        } else {
          throw InputError(full + " = " + TomlValueText(node) +
                           ": expected an array of integers or a spec like \"2:20:2\"");
        }
      } catch (const InputError& e) {
        FailAt(source, node.source(), e.what());
      }
    } else if (key == "train_episodes") {
      p.train_episodes = static_cast<int>(TomlInteger(node, full, source, 1, kMaxEpisodes));
    } else if (key == "eval_episodes") {
      p.eval_episodes = static_cast<int>(TomlInteger(node, full, source, 1, kMaxEpisodes));
    } else if (key == "seeds") {
      p.seeds = static_cast<int>(TomlInteger(node, full, source, 1, kMaxSeeds));
    } else if (key == "seed") {
      p.seed = static_cast<std::uint64_t>(
          TomlInteger(node, full, source, 0, std::numeric_limits<std::int64_t>::max()));
    } else if (key == "log_steps_uavs") {
      p.log_steps_uavs = static_cast<int>(TomlInteger(node, full, source, 0, kMaxUavs));
    } else if (key == "log_steps_episodes") {
      p.log_steps_episodes = static_cast<int>(TomlInteger(node, full, source, 0, kMaxEpisodes));
    } else if (key == "oracle_trials") {
      p.oracle_trials = static_cast<int>(TomlInteger(node, full, source, 0, kMaxEpisodes));
    } else {
      FailAt(source, key_node.source(),
             "unknown key '" + full +
                 "' (the [sweep] table takes uavs, train_episodes, "
                 "eval_episodes, seeds, seed, log_steps_uavs, log_steps_episodes, oracle_trials; "
                 "the episode length is [flight] steps)");
    }
  }
  return p;
}

}  // namespace

const std::vector<std::string>& SweepStrategies() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"ddqn"};
    for (const std::string& h : HeuristicNames()) n.push_back(h);
    return n;
  }();
  return names;
}

std::vector<int> ParseUavsSpec(std::string_view spec) { return ParseUavs(spec, "--uavs"); }

std::uint64_t SweepTrainSeed(std::uint64_t seed, int seed_index) {
  return seed_index == 0
             ? seed
             : DeriveSeed(seed, kSweepSeedStream, static_cast<std::uint64_t>(seed_index));
}

std::uint64_t SweepEvalSeed(std::uint64_t train_seed) {
  return DeriveSeed(train_seed, kSweepEvalStream, 0);
}

std::vector<SweepJob> SweepJobs(const SweepParams& params, const std::string& out) {
  std::vector<int> uavs = params.uavs;
  std::sort(uavs.rbegin(), uavs.rend());
  std::vector<SweepJob> jobs;
  for (int u : uavs) {
    for (int k = 0; k < params.seeds; ++k) {
      SweepJob job;
      job.uavs = u;
      job.seed_index = k;
      job.train_seed = SweepTrainSeed(params.seed, k);
      job.eval_seed = SweepEvalSeed(job.train_seed);
      fs::path dir = fs::path(out) / JobName(u);
      if (params.seeds > 1) dir /= "seed" + std::to_string(k);
      job.dir = dir.string();
      jobs.push_back(job);
    }
  }
  return jobs;
}

std::vector<int> AssignSweepJobs(const std::vector<SweepJob>& jobs, const SweepParams& params,
                                 int ranks) {
  ranks = std::max(1, ranks);
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const double episodes = static_cast<double>(params.train_episodes) + params.eval_episodes;
  const auto cost = [&](std::size_t i) {
    return static_cast<double>(jobs[i].uavs) * jobs[i].uavs * episodes;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  std::vector<double> load(ranks, 0.0);
  std::vector<int> rank_of(jobs.size(), 0);
  for (std::size_t i : order) {
    const int r = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    rank_of[i] = r;
    load[r] += cost(i);
  }
  return rank_of;
}

bool SweepJobDone(const SweepJob& job) { return fs::exists(fs::path(job.dir) / "episodes.csv"); }

void RunSweepJob(const Config& config, const SweepParams& params, const SweepJob& job,
                 const SweepRunOptions& options) {
  EnsureDirectory(job.dir);
  // The job's own config.json, as `fwuav train` writes it, plus how it was evaluated.
  const nlohmann::json j = RunConfigJson(config, "sweep", job.train_seed,
                                         {{"uavs", job.uavs},
                                          {"episodes", params.train_episodes},
                                          {"eval_episodes", params.eval_episodes},
                                          {"eval_seed", job.eval_seed},
                                          {"sweep_seed", params.seed},
                                          {"seed_index", job.seed_index},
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
  RunTrain(config, train);

  const Checkpoint checkpoint = LoadCheckpoint(job.dir);
  SimulateRequest eval;
  eval.strategies = SweepStrategies();
  if (params.oracle_trials > 0) eval.strategies.push_back("oracle");
  eval.oracle_trials = params.oracle_trials;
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
  // Last: its presence marks the job done.
  WriteFileAtomic((fs::path(job.dir) / "episodes.csv").string(), EpisodesCsv(result.episodes));
}

nlohmann::json SweepConfigJson(const Config& config, const SweepParams& params,
                               const SweepRunOptions& options) {
  nlohmann::json run = options.extra.is_object() ? options.extra : nlohmann::json::object();
  run["threads"] = options.threads;
  run["checkpoint_every"] = options.checkpoint_every;
  if (!options.command.empty()) run["command_line"] = options.command;
  nlohmann::json j = RunConfigJson(config, "sweep", params.seed, std::move(run));
  j["sweep"] = {{"uavs", params.uavs},
                {"train_episodes", params.train_episodes},
                {"eval_episodes", params.eval_episodes},
                {"seeds", params.seeds},
                {"log_steps_uavs", params.log_steps_uavs},
                {"log_steps_episodes", params.log_steps_episodes},
                {"oracle_trials", params.oracle_trials}};
  return j;
}

void CheckSameSweep(const nlohmann::json& existing, const nlohmann::json& wanted,
                    const std::string& out) {
  const auto results_part = [](nlohmann::json j) {
    if (j.is_object()) {
      j.erase("version");
      j.erase("run");
    }
    return j;
  };
  const nlohmann::json a = results_part(existing), b = results_part(wanted);
  if (a == b) return;
  const nlohmann::json patch = nlohmann::json::diff(a, b);
  std::string what = "the configuration";
  if (!patch.empty()) {
    const std::string path = patch[0].value("path", "");
    const nlohmann::json::json_pointer ptr(path);
    std::string key = path.substr(path.empty() ? 0 : 1);
    std::replace(key.begin(), key.end(), '/', '.');
    const std::string there = a.contains(ptr) ? a.at(ptr).dump() : "(absent)";
    const std::string now = b.contains(ptr) ? b.at(ptr).dump() : "(absent)";
    what = key + " = " + now + " (the existing sweep has " + there + ")";
  }
  throw InputError("--out = '" + out + "' holds a different sweep: " + what +
                   "; use another --out, or the same parameters to resume it");
}

std::vector<EpisodeResult> ReadEpisodesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  if (!std::getline(in, line) || line != kEpisodesHeader) {
    throw std::runtime_error(path + ":1: not an episodes.csv header");
  }
  std::vector<EpisodeResult> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    const std::vector<std::string_view> f = Split(line, ',');
    if (f.size() != 10) throw std::runtime_error(where + ": expected 10 fields");
    EpisodeResult r;
    r.episode = CsvInt(f[0], where);
    r.strategy = std::string(f[1]);
    r.uavs = CsvInt(f[2], where);
    r.users = CsvInt(f[3], where);
    r.throughput_bits = CsvNumber(f[4], where);
    r.energy_j = CsvNumber(f[5], where);
    r.ee_bits_per_j = CsvNumber(f[6], where);
    r.norm_ee = CsvNumber(f[7], where);
    r.norm_throughput = CsvNumber(f[8], where);
    r.norm_energy = CsvNumber(f[9], where);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string SweepCsv(const SweepParams& params, const std::vector<SweepJob>& jobs) {
  std::string out = std::string(kSweepHeader) + "\n";
  std::vector<int> uavs = params.uavs;
  std::sort(uavs.begin(), uavs.end());
  for (int u : uavs) {
    std::vector<const SweepJob*> of_u;
    for (const SweepJob& job : jobs) {
      if (job.uavs == u) of_u.push_back(&job);
    }
    std::sort(of_u.begin(), of_u.end(),
              [](const SweepJob* a, const SweepJob* b) { return a->seed_index < b->seed_index; });
    std::vector<EpisodeResult> rows;
    for (const SweepJob* job : of_u) {
      std::vector<EpisodeResult> r =
          ReadEpisodesCsv((fs::path(job->dir) / "episodes.csv").string());
      rows.insert(rows.end(), r.begin(), r.end());
    }
    std::vector<std::string> names = SweepStrategies();
    if (params.oracle_trials > 0) names.push_back("oracle");
    for (const std::string& name : names) {
      std::vector<double> ee, tp, en;
      for (const EpisodeResult& r : rows) {
        if (r.strategy != name) continue;
        ee.push_back(r.norm_ee);
        tp.push_back(r.norm_throughput);
        en.push_back(r.norm_energy);
      }
      const MeanCi a = MeanCi95(ee), b = MeanCi95(tp), c = MeanCi95(en);
      out += std::to_string(u) + "," + name + "," + std::to_string(ee.size()) + "," +
             CsvDouble(a.mean) + "," + CsvDouble(a.ci95) + "," + CsvDouble(b.mean) + "," +
             CsvDouble(b.ci95) + "," + CsvDouble(c.mean) + "," + CsvDouble(c.ci95) + "\n";
    }
  }
  return out;
}

std::string RunSweep(const Config& config, const SweepParams& params,
                     const SweepRunOptions& options, Communicator& comm) {
  const auto start = std::chrono::steady_clock::now();
  const int rank = comm.rank();
  const std::string prefix =
      comm.size() > 1 ? "[rank " + std::to_string(rank) + "/" + std::to_string(comm.size()) + "] "
                      : "";
  const auto log = [&](const std::string& line) {
    if (options.log) options.log(prefix + line);
  };
  const std::vector<SweepJob> jobs = SweepJobs(params, options.out);
  const std::vector<int> rank_of = AssignSweepJobs(jobs, params, comm.size());
  const nlohmann::json wanted = SweepConfigJson(config, params, options);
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
                               std::to_string(job.seed_index);
      if (SweepJobDone(job)) {
        log("sweep: " + name + ": already done (" + job.dir + "/episodes.csv)");
        continue;
      }
      const auto job_start = std::chrono::steady_clock::now();
      log("sweep: " + name + " (train seed " + std::to_string(job.train_seed) + "): training " +
          std::to_string(params.train_episodes) + " episodes, then evaluating " +
          std::to_string(params.eval_episodes) + " in " + job.dir + "; " +
          Fixed(Seconds(start), 0) + " s elapsed");
      RunSweepJob(config, params, job, options);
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

SweepConfigFile LoadSweepConfig(std::string_view toml_text, const std::string& source,
                                const std::vector<std::string>& overrides) {
  SweepConfigFile out;
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    FailAt(source, e.source(), std::string(e.description()));
  }
  if (const toml::node* node = doc.get("sweep")) {
    const toml::table* table = node->as_table();
    if (table == nullptr) FailAt(source, node->source(), "'sweep' must be a table ([sweep])");
    out.sweep = ParseSweepTable(*table, source);
  }
  out.config = LoadConfigText(toml_text, source, overrides, {"sweep"});
  return out;
}

}  // namespace fwuav
