#include "experiments/simulate.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>

#include "agents/heuristics.h"
#include "agents/oracle.h"
#include "agents/oracle_transit.h"
#include "experiments/stats.h"
#include "util/errors.h"

namespace fwuav {

PolicyFactory BaselineFactory(const Config& config) {
  const WorldParams world = WorldOf(config);
  const OracleParams oracle = config.oracle;
  auto cache = std::make_shared<OracleSearchCache>();  // each trial searched once, for both
  return [world, oracle, cache](const std::string& name) -> std::unique_ptr<Policy> {
    if (name == "oracle") return std::make_unique<OraclePolicy>(world, oracle, cache);
    if (name == "oracle-transit") {
      return std::make_unique<OracleTransitPolicy>(world, oracle, cache);
    }
    return MakeHeuristic(name, world.flight);
  };
}

std::uint64_t EpisodeSeed(std::uint64_t seed, int episode) {
  return DeriveSeed(seed, RngStream::kTrial, static_cast<std::uint64_t>(episode));
}

Trial EpisodeTrial(const Config& config, int uavs, std::uint64_t seed, int episode) {
  Rng rng(EpisodeSeed(seed, episode));
  Trial trial = DrawTrial(uavs, config.trial, config.flight, rng);
  trial.mobility_seed = DeriveSeed(seed, RngStream::kMobility, static_cast<std::uint64_t>(episode));
  trial.channel_seed = DeriveSeed(seed, RngStream::kChannel, static_cast<std::uint64_t>(episode));
  return trial;
}

WorldParams WorldOf(const Config& c) {
  return {c.flight, c.channel, c.fixed_wing, c.hover, c.mobility};
}

SimulateResult RunSimulate(const Config& config, const SimulateRequest& request) {
  const int episodes = request.episodes;
  const auto& names = request.strategies;
  std::vector<std::vector<EpisodeResult>> results(episodes);
  std::vector<std::vector<StepRecord>> steps(request.log_steps ? episodes : 0);
  std::atomic<int> finished{0};
  std::exception_ptr failure;

#pragma omp parallel num_threads(std::max(1, request.threads))
  {
    // Each worker owns its environment and policies.
    Environment env(WorldOf(config));
    std::map<std::string, std::unique_ptr<Policy>> policies;
    auto policy = [&](const std::string& name) -> Policy& {
      auto& p = policies[name];
      if (!p) p = request.make_policy(name);
      if (!p) throw InputError("unknown strategy '" + name + "'");
      return *p;
    };
#pragma omp for schedule(dynamic, 1)
    for (int e = 0; e < episodes; ++e) {
      try {
        const Trial trial = request.scenario ? *request.scenario
                                             : EpisodeTrial(config, request.uavs, request.seed, e);
        const std::uint64_t episode_seed = EpisodeSeed(request.seed, e);
        const EpisodeResult baseline =
            RunEpisode(env, policy("min-radius"), trial, episode_seed, e);
        for (const std::string& name : names) {
          if (IsOracle(name) && request.oracle_trials >= 0 && e >= request.oracle_trials) continue;
          EpisodeResult r = name == "min-radius" && !request.log_steps
                                ? baseline
                                : RunEpisode(env, policy(name), trial, episode_seed, e,
                                             request.log_steps ? &steps[e] : nullptr);
          Normalise(r, baseline);
          results[e].push_back(r);
        }
      } catch (...) {
#pragma omp critical
        if (!failure) failure = std::current_exception();
      }
      const int done = ++finished;
      if (request.progress && omp_get_thread_num() == 0) request.progress(done, episodes);
    }
  }
  if (failure) std::rethrow_exception(failure);
  SimulateResult out;
  for (int e = 0; e < episodes; ++e) {
    out.episodes.insert(out.episodes.end(), results[e].begin(), results[e].end());
    if (request.log_steps) out.steps.insert(out.steps.end(), steps[e].begin(), steps[e].end());
  }
  if (request.progress) request.progress(episodes, episodes);
  return out;
}

std::string SummaryTable(const std::vector<EpisodeResult>& episodes,
                         const std::vector<std::string>& strategies) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %8s  %-17s  %-17s  %-17s  %14s\n", "strategy", "episodes",
                "norm EE", "norm throughput", "norm energy", "EE [bits/J]");
  out += line;
  for (const std::string& name : strategies) {
    std::vector<double> ee, tp, en, raw;
    for (const EpisodeResult& r : episodes) {
      if (r.strategy != name) continue;
      ee.push_back(r.norm_ee);
      tp.push_back(r.norm_throughput);
      en.push_back(r.norm_energy);
      raw.push_back(r.ee_bits_per_j);
    }
    const MeanCi a = MeanCi95(ee), b = MeanCi95(tp), c = MeanCi95(en), d = MeanCi95(raw);
    std::snprintf(line, sizeof line,
                  "%-14s %8zu  %7.4f ± %-7.4f  %7.4f ± %-7.4f  %7.4f ± %-7.4f  %14.6g\n",
                  name.c_str(), ee.size(), a.mean, a.ci95, b.mean, b.ci95, c.mean, c.ci95, d.mean);
    out += line;
  }
  out +=
      "(mean ± 95 % CI over episodes; each episode normalised to min-radius on the same trial)\n";
  return out;
}

}  // namespace fwuav
