#ifndef FWUAV_PYTHON_VECTOR_SESSION_H_
#define FWUAV_PYTHON_VECTOR_SESSION_H_

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "python/session.h"

namespace fwuav {

// N independent simultaneous-move sessions stepped together by a small pool of worker threads
// (the caller's thread takes part). Env n of a run seeded s flies the CLI's episodes
// n, n + N, n + 2N, ... of seed s, one after another (auto-reset): all episodes have T
// measurements, so the envs end their episodes together.
class VectorSession {
 public:
  VectorSession(const Config& config, int uavs, const std::optional<Trial>& scenario, int num_envs,
                int threads);
  ~VectorSession();
  VectorSession(const VectorSession&) = delete;
  VectorSession& operator=(const VectorSession&) = delete;

  int num_envs() const { return static_cast<int>(sessions_.size()); }
  int uavs() const { return sessions_[0]->uavs(); }
  int observation_size() const { return sessions_[0]->observation_size(); }
  int threads() const { return threads_; }

  // Starts env n on episode n of `seed`; obs: N x U x D.
  void Reset(std::uint64_t seed, std::span<float> obs);

  // Applies actions (N x U) and measures; an env whose episode ended is reset to its next
  // episode, `final_obs` then holds the last observation of the ended one (else a copy of obs),
  // truncated[n] = 1. rewards, throughput_bits, energy_j: N x U, of the step just taken.
  // Actions are checked for every env before any env steps (std::invalid_argument naming env,
  // UAV and value).
  void Step(std::span<const int> actions, std::span<float> obs, std::span<double> rewards,
            std::span<std::uint8_t> truncated, std::span<float> final_obs,
            std::span<double> throughput_bits, std::span<double> energy_j);

 private:
  void StepOne(int n);
  void RunParallel(const std::function<void(int)>& work);
  void WorkerLoop(int worker);

  std::vector<std::unique_ptr<Session>> sessions_;
  std::vector<int> next_episode_;
  std::uint64_t seed_ = 0;
  bool started_ = false;
  int threads_;

  // The current job.
  std::span<const int> actions_;
  std::span<float> obs_, final_obs_;
  std::span<double> rewards_, throughput_bits_, energy_j_;
  std::span<std::uint8_t> truncated_;

  // The pool.
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(int)>* work_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace fwuav

#endif  // FWUAV_PYTHON_VECTOR_SESSION_H_
