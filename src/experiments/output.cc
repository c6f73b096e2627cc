#include "experiments/output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "util/errors.h"
#include "util/machine.h"
#include "util/text.h"

namespace fwuav {

void EnsureDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output folder " + dir + ": " + ec.message());
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw OutputError("cannot write " + path + ": " + std::strerror(err));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError("cannot write " + path + ": " + std::strerror(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError("cannot write " + path + ": " + std::strerror(err));
  }
}

DirectoryLock::DirectoryLock(const std::string& dir) {
  EnsureDirectory(dir);
  const std::string path = dir + "/.fwuav.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot create " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError("--out = '" + dir + "': another fwuav run is using this folder");
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

nlohmann::json RunConfigJson(const Config& config, const std::string& command, std::uint64_t seed,
                             nlohmann::json run) {
  nlohmann::json j = ConfigToJson(config);
  j["seed"] = seed;
  j["version"] = FwuavVersion();
  j["command"] = command;
  if (!run.is_object()) run = nlohmann::json::object();
  run["machine"] = {{"cpu", CpuModel()}, {"compile_flags", CompileFlags()}};
  // What built this binary; part of "run", so comparisons on resume ignore it.
  const BuildCommit build = FwuavBuildCommit();
  run["build"] = {{"commit", build.commit}, {"dirty", build.dirty}};
  j["run"] = std::move(run);
  return j;
}

std::string EpisodesCsv(std::span<const EpisodeResult> rows) {
  std::string out = std::string(kEpisodesHeader) + "\n";
  for (const EpisodeResult& r : rows) {
    out += std::to_string(r.episode) + "," + r.strategy + "," + std::to_string(r.uavs) + "," +
           std::to_string(r.users) + "," + CsvDouble(r.throughput_bits) + "," +
           CsvDouble(r.energy_j) + "," + CsvDouble(r.ee_bits_per_j) + "," + CsvDouble(r.norm_ee) +
           "," + CsvDouble(r.norm_throughput) + "," + CsvDouble(r.norm_energy) + "\n";
  }
  return out;
}

std::string StepsCsv(std::span<const StepRecord> rows) {
  std::string out = std::string(kStepsHeader) + "\n";
  for (const StepRecord& s : rows) {
    out += std::to_string(s.episode) + "," + s.strategy + "," + std::to_string(s.t) + "," +
           std::to_string(s.uav) + "," + CsvDouble(s.x_m) + "," + CsvDouble(s.y_m) + "," +
           CsvDouble(s.radius_m) + "," + CsvDouble(s.height_m) + "," + CsvDouble(s.speed_mps) +
           "," + std::to_string(s.action) + "," + std::to_string(s.users_served) + "," +
           CsvDouble(s.throughput_bits) + "," + CsvDouble(s.energy_j) + "\n";
  }
  return out;
}

}  // namespace fwuav
