#include "python/vector_session.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "sim/kinematics.h"
#include "util/errors.h"

namespace fwuav {

VectorSession::VectorSession(const Config& config, int uavs, const std::optional<Trial>& scenario,
                             int num_envs, int threads) {
  if (num_envs < 1 || num_envs > 65536) {
    throw InputError("num_envs = " + std::to_string(num_envs) + ": must be in [1, 65536]");
  }
  if (threads < 1 || threads > 256) {
    throw InputError("threads = " + std::to_string(threads) + ": must be in [1, 256]");
  }
  threads_ = std::min(threads, num_envs);
  for (int n = 0; n < num_envs; ++n) {
    sessions_.push_back(
        std::make_unique<Session>(config, uavs, scenario, Communication::kPrevious));
  }
  next_episode_.assign(static_cast<std::size_t>(num_envs), 0);
  errors_.resize(static_cast<std::size_t>(threads_));
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

VectorSession::~VectorSession() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void VectorSession::WorkerLoop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* work;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      work = work_;
    }
    try {
      (*work)(worker);
    } catch (...) {
      errors_[worker] = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) finished_.notify_one();
    }
  }
}

void VectorSession::RunParallel(const std::function<void(int)>& envs) {
  // Worker w takes the contiguous block of envs [N w / W, N (w + 1) / W).
  const int n = num_envs();
  const std::function<void(int)> block = [&](int w) {
    for (int e = n * w / threads_; e < n * (w + 1) / threads_; ++e) envs(e);
  };
  std::fill(errors_.begin(), errors_.end(), nullptr);
  if (threads_ > 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    work_ = &block;
    pending_ = threads_ - 1;
    ++generation_;
  }
  wake_.notify_all();
  try {
    block(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  if (threads_ > 1) {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return pending_ == 0; });
  }
  for (const std::exception_ptr& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

void VectorSession::Reset(std::uint64_t seed, std::span<float> obs) {
  seed_ = seed;
  const auto d = static_cast<std::size_t>(uavs() * observation_size());
  RunParallel([&](int n) {
    sessions_[n]->Reset(seed, n, "");
    next_episode_[n] = n + num_envs();
    sessions_[n]->ObserveAll(obs.subspan(n * d, d));
  });
  started_ = true;
}

void VectorSession::StepOne(int n) {
  Session& s = *sessions_[n];
  const auto u = static_cast<std::size_t>(uavs());
  const std::size_t d = u * static_cast<std::size_t>(observation_size());
  s.Step(actions_.subspan(n * u, u));
  const std::span<const double> r = s.rewards();
  std::copy(r.begin(), r.end(), rewards_.begin() + static_cast<std::ptrdiff_t>(n * u));
  for (std::size_t i = 0; i < u; ++i) {
    throughput_bits_[n * u + i] = s.env().throughput_bits()[i];
    energy_j_[n * u + i] = s.env().energy_j()[i];
  }
  const std::span<float> obs = obs_.subspan(n * d, d);
  const std::span<float> final_obs = final_obs_.subspan(n * d, d);
  s.ObserveAll(final_obs);
  truncated_[n] = s.done() ? 1 : 0;
  if (s.done()) {
    s.Reset(seed_, next_episode_[n], "");
    next_episode_[n] += num_envs();
    s.ObserveAll(obs);
  } else {
    std::copy(final_obs.begin(), final_obs.end(), obs.begin());
  }
}

void VectorSession::Step(std::span<const int> actions, std::span<float> obs,
                         std::span<double> rewards, std::span<std::uint8_t> truncated,
                         std::span<float> final_obs, std::span<double> throughput_bits,
                         std::span<double> energy_j) {
  if (!started_) throw std::logic_error("call reset() before step()");
  const int u = uavs();
  if (actions.size() != static_cast<std::size_t>(num_envs() * u)) {
    throw InputError("expected " + std::to_string(num_envs() * u) + " actions, got " +
                     std::to_string(actions.size()));
  }
  for (int n = 0; n < num_envs(); ++n) {
    for (int i = 0; i < u; ++i) {
      const int a = actions[n * u + i];
      if (a < 0 || a >= kNumActions) {
        throw InputError("actions[" + std::to_string(n) + ", " + std::to_string(i) + "] (env " +
                         std::to_string(n) + ", uav_" + std::to_string(i) +
                         ") = " + std::to_string(a) + ": must be in 0..4");
      }
    }
  }
  actions_ = actions;
  obs_ = obs;
  rewards_ = rewards;
  truncated_ = truncated;
  final_obs_ = final_obs;
  throughput_bits_ = throughput_bits;
  energy_j_ = energy_j;
  RunParallel([this](int n) { StepOne(n); });
}

}  // namespace fwuav
