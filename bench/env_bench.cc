// Benchmarks of the environment's hot loop (model.md §3 channel step) and of whole heuristic
// episodes, at the paper's densities (lambda_uav = 0.2 /km^2, lambda_user = 10 /km^2, so ~50
// users per UAV and ~50 U^2 links per step).
//   build/release/bench/fwuav_bench --benchmark_filter='BM_EnvStep|BM_Episode'
// cycles_per_link = nominal clock / links per second. The nominal clock is Google Benchmark's
// (from /proc/cpuinfo "cpu MHz", the figure of its "Run on (N X ... MHz CPU s)" header line:
// lscpu shows no MHz on the project's VM), or FWUAV_NOMINAL_GHZ if set. It is an inverted rate
// on the same CPU time as links_per_s, which the console prints with an "s" suffix: the value is
// cycles per link.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <vector>

#include "agents/heuristics.h"
#include "experiments/episode.h"
#include "experiments/simulate.h"
#include "sim/environment.h"

namespace fwuav {
namespace {

double NominalHz() {
  if (const char* ghz = std::getenv("FWUAV_NOMINAL_GHZ")) return std::atof(ghz) * 1e9;
  return benchmark::CPUInfo::Get().cycles_per_second;
}

// links_per_s and cycles_per_link for `links` link evaluations per iteration.
void LinkCounters(benchmark::State& state, double links) {
  state.counters["links_per_s"] =
      benchmark::Counter(links * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["cycles_per_link"] =
      benchmark::Counter(links * state.iterations() / NominalHz(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Environment steps of `config`'s world on its first trial of `uavs` UAVs, radius alternating
// up and down so that positions change every step.
void RunEnvSteps(benchmark::State& state, Config config, int uavs) {
  config.flight.steps = 1 << 30;  // never done
  const Trial trial = EpisodeTrial(config, uavs, 1, 0);
  Environment env(WorldOf(config));
  env.Reset(trial);
  std::vector<int> up(uavs, 1), down(uavs, 2);
  bool flip = false;
  for (auto _ : state) {
    env.Step(flip ? down : up);
    flip = !flip;
    benchmark::DoNotOptimize(env.total_throughput_bits());
  }
  const double links = static_cast<double>(uavs) * trial.users();
  state.counters["users"] = trial.users();
  LinkCounters(state, links);
}

void BM_EnvStep(benchmark::State& state) {
  RunEnvSteps(state, Config{}, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_EnvStep)->ArgName("uavs")->Arg(2)->Arg(10)->Arg(20)->Arg(50)->Arg(100);

// BM_EnvStep with the channel model of model.md §11 selected: model 0 = paper, 1 = al-hourani
// (urban), 2 = 3gpp-uma-av, 3 = 3gpp-umi-av; los 0 = db-mean, 1 = power-mean, 2 = sampled (the
// paper model ignores it); the default cone antenna. Model 0 is BM_EnvStep itself, for
// side-by-side ratios.
void BM_EnvStepModel(benchmark::State& state) {
  Config config;
  config.channel.model = static_cast<ChannelModel>(state.range(0));
  config.channel.los = state.range(1) == 0   ? LosMode::kDbMean
                       : state.range(1) == 1 ? LosMode::kPowerMean
                                             : LosMode::kSampled;
  RunEnvSteps(state, config, static_cast<int>(state.range(2)));
}
BENCHMARK(BM_EnvStepModel)
    ->ArgNames({"model", "los", "uavs"})
    ->Args({0, 0, 20})
    ->Args({1, 0, 20})
    ->Args({1, 1, 20})
    ->Args({2, 0, 20})
    ->Args({2, 1, 20})
    ->Args({3, 0, 20})
    ->Args({3, 1, 20})
    ->Args({1, 2, 20})
    ->Args({2, 2, 20})
    ->Args({3, 2, 20});

void BM_Episode(benchmark::State& state) {
  const int uavs = static_cast<int>(state.range(0));
  Config config;  // T = 250
  const Trial trial = EpisodeTrial(config, uavs, 1, 0);
  Environment env(WorldOf(config));
  RandomWalkPolicy policy(config.flight);
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunEpisode(env, policy, trial, 1, 0).ee_bits_per_j);
  }
  const double links = static_cast<double>(uavs) * trial.users() * config.flight.steps;
  LinkCounters(state, links);
}
BENCHMARK(BM_Episode)
    ->ArgName("uavs")
    ->Arg(2)
    ->Arg(10)
    ->Arg(20)
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fwuav
