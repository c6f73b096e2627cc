#ifndef FWUAV_EXPERIMENTS_OUTPUT_H_
#define FWUAV_EXPERIMENTS_OUTPUT_H_

#include <nlohmann/json_fwd.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/config.h"
#include "experiments/episode.h"

namespace fwuav {

// A failure to write an output file (disk full, unwritable folder): exit status 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `content` to `path` atomically: a temporary file beside it, flushed and fsync'ed,
// then renamed over `path`. A failed write leaves no file under the final name and an existing
// file intact. Throws OutputError.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Creates `dir` (and parents) if needed. Throws OutputError.
void EnsureDirectory(const std::string& dir);

// An exclusive advisory lock (flock) on DIR/.fwuav.lock, held while the object lives: a second
// run pointed at the same output folder refuses to start instead of interleaving its files.
// The kernel drops the lock when the process dies, so a SIGKILLed run never leaves it stale.
class DirectoryLock {
 public:
  // Creates `dir` if needed. Throws InputError (exit 2) if another process holds the
  // lock, OutputError if the lock file cannot be created.
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// The config.json of a run (model.md §10): every parameter (ConfigToJson), "seed", "version",
// "command", and `run` (the command's own details) with "machine" added: the CPU model and the
// compile flags, since with -march=native results are bit-identical per CPU, not across CPUs.
nlohmann::json RunConfigJson(const Config& config, const std::string& command, std::uint64_t seed,
                             nlohmann::json run);

// The CSV files of model.md §10.
std::string EpisodesCsv(std::span<const EpisodeResult> rows);
std::string StepsCsv(std::span<const StepRecord> rows);

inline constexpr const char* kEpisodesHeader =
    "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
    "norm_throughput,norm_energy";
inline constexpr const char* kStepsHeader =
    "episode,strategy,t,uav,x_m,y_m,radius_m,height_m,speed_mps,action,users_served,"
    "throughput_bits,energy_j";

}  // namespace fwuav

#endif  // FWUAV_EXPERIMENTS_OUTPUT_H_
