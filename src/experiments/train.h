#ifndef FWUAV_EXPERIMENTS_TRAIN_H_
#define FWUAV_EXPERIMENTS_TRAIN_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agents/ddqn_policy.h"
#include "config/config.h"
#include "experiments/episode.h"
#include "experiments/simulate.h"

namespace fwuav {

// The checkpoint file of a train folder, and the format tag checked on load.
inline constexpr const char* kCheckpointFile = "checkpoint.safetensors";
inline constexpr const char* kCheckpointFormat = "fwuav-checkpoint";
inline constexpr int kCheckpointVersion = 1;

inline constexpr const char* kTrainingHeader =
    "episode,epsilon,strategy,ee_bits_per_j,throughput_bits,energy_j,norm_ee,norm_throughput,"
    "norm_energy";

struct TrainRequest {
  int uavs = 10;
  int episodes = 100;
  std::uint64_t seed = 1;
  std::string out;            // train folder
  int checkpoint_every = 10;  // episodes between checkpoints (and one at the end)
  bool resume = false;        // continue from out/checkpoint.safetensors
  int threads = 1;            // agents' training steps of one timestep in parallel
  std::string config_json;    // written to out/config.json when a run starts (not on resume)
  std::function<void(int done, int total, double epsilon, double recent_norm_ee)> progress;
};

// A loaded checkpoint: the fleet, the configuration it was trained with, and where it stopped.
struct Checkpoint {
  Config config;
  int uavs = 0;
  int episodes_done = 0;
  std::uint64_t seed = 0;
  std::unique_ptr<DdqnFleet> fleet;
};

// Writes the checkpoint atomically (temporary file, fsync, rename).
void SaveCheckpoint(const std::string& path, const Config& config, std::uint64_t seed,
                    int episodes_done, const DdqnFleet& fleet);

// Reads a checkpoint file, or a train folder's latest checkpoint. Throws FormatError (bad or
// truncated file, wrong format or version) or std::runtime_error (unreadable).
Checkpoint LoadCheckpoint(const std::string& file_or_folder);

// `fwuav train`: each episode a fresh trial (EpisodeTrial(seed, e)); the ddqn, trained as it
// flies (with exploration), and every heuristic on it, normalised to min-radius; one row per
// strategy appended to out/training.csv; checkpoints every `checkpoint_every` episodes and at
// the end. With `resume`, continues from the checkpoint and reaches the same final state as an
// uninterrupted run. Returns the final checkpoint path.
std::string RunTrain(const Config& config, const TrainRequest& request);

// A factory of greedy policies of the checkpoint's learner, named by its ddqn.name ("ddqn" for
// the paper's; one fleet copy per call), plus the baselines of BaselineFactory (heuristics and
// oracles), for RunSimulate.
PolicyFactory CheckpointPolicyFactory(const Checkpoint& checkpoint, const Config& config);

}  // namespace fwuav

#endif  // FWUAV_EXPERIMENTS_TRAIN_H_
