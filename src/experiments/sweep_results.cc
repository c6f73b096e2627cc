#include "experiments/sweep_results.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "agents/oracle_transit.h"
#include "experiments/output.h"
#include "experiments/stats.h"
#include "util/errors.h"
#include "util/text.h"

namespace fwuav {
namespace {

namespace fs = std::filesystem;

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

// A sweep written by a build that lacked a configuration key ran with the key's default (a new
// key's default keeps the old behaviour): absent keys of the configuration sections read as
// their defaults, so that such a sweep still resumes. Not those of "sweep", which
// SweepConfigJson writes in its own form.
nlohmann::json WithDefaultKeys(nlohmann::json j) {
  if (!j.is_object()) return j;
  const nlohmann::json defaults = ConfigToJson(Config{});
  for (const auto& [section, members] : defaults.items()) {
    if (section == "sweep" || !j.contains(section) || !j[section].is_object()) continue;
    for (const auto& [name, value] : members.items()) {
      if (!j[section].contains(name)) j[section][name] = value;
    }
  }
  return j;
}

// The learners of a sweep's config.json as SweepConfigJson lists them, each one's [ddqn] with
// the keys an older file lacks at their defaults; absent (the default), the sweep's own ddqn.
nlohmann::json LearnerList(const nlohmann::json& j) {
  const nlohmann::json own = j.is_object() && j.contains("ddqn") ? j["ddqn"] : nlohmann::json();
  nlohmann::json list =
      j.is_object() && j.contains("sweep") && j["sweep"].is_object() &&
              j["sweep"].contains("learners")
          ? j["sweep"]["learners"]
          : nlohmann::json::array({{{"spec", "ddqn"}, {"name", "ddqn"}, {"ddqn", own}}});
  const nlohmann::json defaults = ConfigToJson(Config{})["ddqn"];
  for (nlohmann::json& l : list) {
    if (!l.is_object() || !l.contains("ddqn") || !l["ddqn"].is_object()) continue;
    for (const auto& [name, value] : defaults.items()) {
      if (!l["ddqn"].contains(name)) l["ddqn"][name] = value;
    }
  }
  return list;
}

}  // namespace

bool SweepJobDone(const SweepJob& job) { return fs::exists(fs::path(job.dir) / "episodes.csv"); }

nlohmann::json SweepConfigJson(const Config& config, const SweepRunOptions& options,
                               const std::vector<SweepLearner>& learners) {
  const SweepParams& params = config.sweep;
  nlohmann::json run = options.extra.is_object() ? options.extra : nlohmann::json::object();
  run["threads"] = options.threads;
  run["checkpoint_every"] = options.checkpoint_every;
  if (!options.command.empty()) run["command_line"] = options.command;
  nlohmann::json j = RunConfigJson(config, "sweep", params.seed, std::move(run));
  // Replaces ConfigToJson's "sweep" (whose seed is "seed" above, and learners below).
  j["sweep"] = {{"uavs", params.uavs},
                {"train_episodes", params.train_episodes},
                {"eval_episodes", params.eval_episodes},
                {"seeds", params.seeds},
                {"log_steps_uavs", params.log_steps_uavs},
                {"log_steps_episodes", params.log_steps_episodes},
                {"oracle_trials", params.oracle_trials}};
  // Only beyond the default, so that a sweep of the sweep's own learner compares as before.
  if (params.learners != std::vector<std::string>{"ddqn"}) {
    nlohmann::json list = nlohmann::json::array();
    for (const SweepLearner& l : learners) {
      list.push_back(
          {{"spec", l.spec}, {"name", l.name()}, {"ddqn", ConfigToJson(l.config)["ddqn"]}});
    }
    j["sweep"]["learners"] = list;
  }
  // The same: a sweep in no named world compares with one written before worlds existed.
  if (!params.world.empty()) j["sweep"]["world"] = params.world;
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
  nlohmann::json a = results_part(WithDefaultKeys(existing)), b = results_part(wanted);
  // A sweep may grow by learners appended to its list: each learner's jobs are trained and
  // evaluated apart, so those of the learners it has stay valid and only the new ones run.
  const nlohmann::json have = LearnerList(a), want = LearnerList(b);
  if (have.size() <= want.size() && std::equal(have.begin(), have.end(), want.begin())) {
    for (nlohmann::json* j : {&a, &b}) {
      if (j->contains("sweep") && (*j)["sweep"].is_object()) (*j)["sweep"].erase("learners");
    }
  }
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
    std::sort(of_u.begin(), of_u.end(), [](const SweepJob* a, const SweepJob* b) {
      return std::pair(a->learner, a->seed_index) < std::pair(b->learner, b->seed_index);
    });
    std::vector<EpisodeResult> rows;
    for (const SweepJob* job : of_u) {
      std::vector<EpisodeResult> r =
          ReadEpisodesCsv((fs::path(job->dir) / "episodes.csv").string());
      rows.insert(rows.end(), r.begin(), r.end());
    }
    std::vector<std::string> learner_names;
    for (const SweepJob& job : jobs) {
      if (job.uavs == u && job.seed_index == 0) learner_names.push_back(job.learner_name);
    }
    for (const std::string& name : SweepStrategies(learner_names, params.oracle_trials > 0)) {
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

}  // namespace fwuav
