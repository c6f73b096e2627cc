#include "experiments/train.h"

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agents/heuristics.h"
#include "experiments/output.h"
#include "nn/safetensors.h"
#include "util/errors.h"
#include "util/text.h"

namespace fwuav {

namespace {

namespace fs = std::filesystem;

std::string TrainingRow(const EpisodeResult& r, double epsilon) {
  return std::to_string(r.episode) + "," + CsvDouble(epsilon) + "," + r.strategy + "," +
         CsvDouble(r.ee_bits_per_j) + "," + CsvDouble(r.throughput_bits) + "," +
         CsvDouble(r.energy_j) + "," + CsvDouble(r.norm_ee) + "," + CsvDouble(r.norm_throughput) +
         "," + CsvDouble(r.norm_energy) + "\n";
}

// The rows of an existing training.csv for episodes < `episodes`, header included.
std::string TruncatedTrainingCsv(const std::string& path, int episodes) {
  std::ifstream in(path);
  std::string out = std::string(kTrainingHeader) + "\n";
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    const std::optional<int> episode = ParseInteger<int>(line.substr(0, comma));
    if (episode && *episode < episodes) out += line + "\n";
  }
  return out;
}

}  // namespace

void SaveCheckpoint(const std::string& path, const Config& config, std::uint64_t seed,
                    int episodes_done, const DdqnFleet& fleet) {
  TensorMap m;
  fleet.Save(m);
  m.metadata["format"] = kCheckpointFormat;
  m.metadata["format_version"] = std::to_string(kCheckpointVersion);
  m.metadata["uavs"] = std::to_string(fleet.uavs());
  m.metadata["episodes_done"] = std::to_string(episodes_done);
  m.metadata["seed"] = std::to_string(seed);
  m.metadata["config"] = ConfigToJson(config).dump();
  try {
    WriteSafetensors(path, m);
  } catch (const std::exception& e) {
    throw OutputError(std::string("checkpoint ") + path + ": " + e.what());
  }
}

Checkpoint LoadCheckpoint(const std::string& file_or_folder) {
  std::string path = file_or_folder;
  if (fs::is_directory(path)) path = (fs::path(path) / kCheckpointFile).string();
  if (!fs::exists(path)) throw FormatError("checkpoint " + path + ": no such file");
  TensorMap m;
  try {
    m = ReadSafetensors(path);
  } catch (const FormatError& e) {
    throw FormatError("checkpoint " + path + ": " + e.what());
  }
  auto meta = [&](const std::string& key) -> const std::string& {
    if (!m.metadata.count(key))
      throw FormatError("checkpoint " + path + ": no metadata '" + key + "'");
    return m.metadata.at(key);
  };
  if (meta("format") != kCheckpointFormat) {
    throw FormatError("checkpoint " + path + ": format '" + meta("format") + "' is not " +
                      kCheckpointFormat);
  }
  if (meta("format_version") != std::to_string(kCheckpointVersion)) {
    throw FormatError("checkpoint " + path + ": format_version " + meta("format_version") +
                      ", this build reads version " + std::to_string(kCheckpointVersion));
  }
  Checkpoint c;
  try {
    c.config = ConfigFromJson(nlohmann::json::parse(meta("config")), "checkpoint config");
    const auto integer = [&](const std::string& key, auto type) {
      const auto value = ParseInteger<decltype(type)>(meta(key));
      if (!value)
        throw FormatError("checkpoint " + path + ": metadata " + key + " = '" + meta(key) +
                          "' is not an integer in range");
      return *value;
    };
    c.uavs = integer("uavs", int{});
    c.episodes_done = integer("episodes_done", int{});
    c.seed = integer("seed", std::uint64_t{});
  } catch (const FormatError&) {
    throw;
  } catch (const std::exception& e) {
    throw FormatError("checkpoint " + path + ": bad metadata: " + e.what());
  }
  if (c.uavs < 1 || c.uavs > 100000 || c.episodes_done < 0) {
    throw FormatError("checkpoint " + path + ": bad uavs or episodes_done");
  }
  c.fleet = std::make_unique<DdqnFleet>(c.config.ddqn, c.uavs, c.seed);
  try {
    c.fleet->Load(m);
  } catch (const FormatError& e) {
    throw FormatError("checkpoint " + path + ": " + e.what());
  }
  return c;
}

std::string RunTrain(const Config& config, const TrainRequest& request) {
  std::string ckpt_path = (fs::path(request.out) / kCheckpointFile).string();
  const std::string csv_path = (fs::path(request.out) / "training.csv").string();
  const DirectoryLock lock(request.out);
  DdqnFleet fleet(config.ddqn, request.uavs, request.seed);
  fleet.threads = request.threads;
  int start = 0;
  if (!request.resume && fs::exists(ckpt_path)) {
    throw InputError("--out = '" + request.out +
                     "' already holds a training run; pass --resume to continue it");
  }
  if (request.resume && fs::exists(ckpt_path)) {
    Checkpoint c = LoadCheckpoint(ckpt_path);
    if (c.uavs != request.uavs || c.seed != request.seed) {
      throw InputError("--resume: the checkpoint in " + request.out + " is for --uavs " +
                       std::to_string(c.uavs) + " --seed " + std::to_string(c.seed));
    }
    if (ConfigToJson(c.config) != ConfigToJson(config)) {
      throw InputError("--resume: the configuration differs from the checkpoint's in " +
                       request.out + " (resume with the same --config/--set/--steps)");
    }
    c.fleet->threads = request.threads;
    fleet = std::move(*c.fleet);
    start = c.episodes_done;
  }
  if (start == 0 && !request.config_json.empty()) {
    WriteFileAtomic((fs::path(request.out) / "config.json").string(), request.config_json);
  }
  WriteFileAtomic(csv_path, start > 0 ? TruncatedTrainingCsv(csv_path, start)
                                      : std::string(kTrainingHeader) + "\n");
  std::ofstream csv(csv_path, std::ios::app);
  if (!csv) throw OutputError("cannot append to " + csv_path);

  Environment env(WorldOf(config));
  DdqnPolicy ddqn(fleet, DdqnPolicy::Mode::kTrain);
  std::vector<std::unique_ptr<Policy>> heuristics;
  for (const std::string& name : HeuristicNames())
    heuristics.push_back(MakeHeuristic(name, config.flight));
  std::deque<double> recent;  // ddqn's normalised EE over the last 10 episodes
  for (int e = start; e < request.episodes; ++e) {
    const Trial trial = EpisodeTrial(config, request.uavs, request.seed, e);
    const std::uint64_t episode_seed = EpisodeSeed(request.seed, e);
    const double epsilon = fleet.epsilon();  // at the start of the episode
    std::vector<EpisodeResult> rows;
    rows.push_back(RunEpisode(env, ddqn, trial, episode_seed, e));
    for (auto& h : heuristics) rows.push_back(RunEpisode(env, *h, trial, episode_seed, e));
    const EpisodeResult baseline = rows[1];  // min-radius
    std::string text;
    for (EpisodeResult& r : rows) {
      Normalise(r, baseline);
      text += TrainingRow(r, epsilon);
    }
    csv << text << std::flush;
    if (!csv) throw OutputError("cannot append to " + csv_path);
    recent.push_back(rows[0].norm_ee);
    if (recent.size() > 10) recent.pop_front();
    const bool last = e + 1 == request.episodes;
    if (last || (request.checkpoint_every > 0 && (e + 1) % request.checkpoint_every == 0)) {
      SaveCheckpoint(ckpt_path, config, request.seed, e + 1, fleet);
    }
    if (request.progress) {
      double sum = 0.0;
      for (double v : recent) sum += v;
      request.progress(e + 1, request.episodes, fleet.epsilon(), sum / recent.size());
    }
  }
  if (start >= request.episodes && !fs::exists(ckpt_path)) {
    SaveCheckpoint(ckpt_path, config, request.seed, start, fleet);
  }
  return ckpt_path;
}

PolicyFactory CheckpointPolicyFactory(const Checkpoint& checkpoint, const Config& config) {
  const PolicyFactory baselines = BaselineFactory(config);
  // Serialise once; each worker thread gets its own fleet copy (GreedyAction uses workspaces).
  auto tensors = std::make_shared<TensorMap>();
  checkpoint.fleet->Save(*tensors);
  const DdqnParams params = checkpoint.config.ddqn;
  const int uavs = checkpoint.uavs;
  const std::uint64_t seed = checkpoint.seed;
  struct Owned : DdqnPolicy {
    Owned(std::unique_ptr<DdqnFleet> f) : DdqnPolicy(*f, Mode::kGreedy), fleet(std::move(f)) {}
    std::unique_ptr<DdqnFleet> fleet;
  };
  return [=](const std::string& name) -> std::unique_ptr<Policy> {
    if (name != params.name) return baselines(name);
    auto fleet = std::make_unique<DdqnFleet>(params, uavs, seed);
    fleet->Load(*tensors);
    return std::make_unique<Owned>(std::move(fleet));
  };
}

}  // namespace fwuav
