#include "agents/oracle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agents/heuristics.h"
#include "model/channel.h"
#include "model/energy.h"
#include "sim/kinematics.h"
#include "util/rng.h"

namespace fwuav {

namespace {

// Scores static orbit configurations on one trial, one UAV at a time: the received powers of
// the other UAVs at every user and timestep are summarised (total, strongest) once per UAV, so a
// candidate of UAV i costs T * N link evaluations instead of T * N * U.
class StaticScorer {
 public:
  StaticScorer(const WorldParams& world, const Trial& trial)
      : world_(world), trial_(trial), channel_(world.channel) {
    channel_.channel_seed = trial.channel_seed;  // the environment's draws (los = sampled)
    steps_ = world.flight.steps;
    n_ = static_cast<std::size_t>(trial.users());
    s_.resize(n_);
    total_.resize(steps_ * n_);
    best_.resize(steps_ * n_);
  }

  // Fills the per-(t, user) total and strongest received power of every UAV except `skip`.
  void Summarise(const std::vector<double>& r, const std::vector<double>& h, int skip) {
    std::fill(total_.begin(), total_.end(), 0.0);
    std::fill(best_.begin(), best_.end(), 0.0);
    for (int i = 0; i < trial_.uavs(); ++i) {
      if (i == skip) continue;
      ForEachStep(i, r[i], h[i], [&](int t) {
        double* tot = &total_[t * n_];
        double* best = &best_[t * n_];
        for (std::size_t j = 0; j < n_; ++j) {
          tot[j] += s_[j];
          best[j] = std::max(best[j], s_[j]);
        }
      });
    }
  }

  // Total bits over the episode with UAV i at (r, h) against the summarised others.
  double Bits(int i, double r, double h) {
    double bits = 0.0;
    ForEachStep(i, r, h, [&](int t) {
      bits += StepBitsWithCandidate(world_.channel, world_.flight.timestep_s, s_,
                                    std::span(&total_[t * n_], n_), std::span(&best_[t * n_], n_));
    });
    return bits;
  }

 private:
  // Computes s_ = received powers of UAV i at every user for each timestep and calls f(t).
  template <typename F>
  void ForEachStep(int i, double r, double h, F f) {
    const double v = OptimalSpeedMps(r, world_.fixed_wing);
    const double dphi = PhaseAdvanceRad(r, v, world_.flight.timestep_s);
    double phase = trial_.phase_rad[i];
    for (int t = 0; t < steps_; ++t) {
      const double x = trial_.center_x_m[i] + r * std::cos(phase);
      const double y = trial_.center_y_m[i] + r * std::sin(phase);
      ReceivedPowersW(channel_, trial_.user_x_m, trial_.user_y_m, x, y, h, s_);
      f(t);
      phase = std::fmod(phase + dphi, 2.0 * std::numbers::pi);
    }
  }

  const WorldParams& world_;
  const Trial& trial_;
  ChannelParams channel_;
  int steps_;
  std::size_t n_;
  std::vector<double> s_, total_, best_;
};

double FleetEnergyJ(const WorldParams& w, const std::vector<double>& r) {
  double e = 0.0;
  for (double ri : r) e += OptimalOrbitPowerW(ri, w.fixed_wing);
  return e * w.flight.timestep_s * w.flight.steps;
}

// Grid values of `grid` within `half_width` of `centre`.
std::vector<double> Around(const std::vector<double>& grid, double centre, double half_width) {
  std::vector<double> out;
  for (double g : grid) {
    if (std::abs(g - centre) <= half_width + 1e-9) out.push_back(g);
  }
  return out;
}

std::vector<double> Every(const std::vector<double>& grid, double step, double unit) {
  const int stride = std::max(1, static_cast<int>(std::lround(step / unit)));
  std::vector<double> out;
  for (std::size_t k = 0; k < grid.size(); k += stride) out.push_back(grid[k]);
  if (out.back() != grid.back()) out.push_back(grid.back());
  return out;
}

}  // namespace

namespace {

// Two trials are the same when every drawn quantity is (neighbours follow from the centers).
bool SameTrial(const Trial& a, const Trial& b) {
  return a.area_m == b.area_m && a.user_x_m == b.user_x_m && a.user_y_m == b.user_y_m &&
         a.center_x_m == b.center_x_m && a.center_y_m == b.center_y_m &&
         a.phase_rad == b.phase_rad && a.radius_m == b.radius_m && a.height_m == b.height_m &&
         a.mobility_seed == b.mobility_seed && a.channel_seed == b.channel_seed;
}

}  // namespace

std::optional<EpisodeStart> OracleSearchCache::Find(const Trial& trial,
                                                    std::uint64_t episode_seed) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_) {
    if (e.episode_seed == episode_seed && SameTrial(e.trial, trial)) return e.start;
  }
  return std::nullopt;
}

void OracleSearchCache::Insert(const Trial& trial, std::uint64_t episode_seed,
                               const EpisodeStart& start) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (entries_.size() == kEntries) entries_.pop_front();
  entries_.push_back({trial, episode_seed, start});
}

OraclePolicy::OraclePolicy(const WorldParams& world, const OracleParams& params,
                           std::shared_ptr<OracleSearchCache> cache)
    : world_(world), params_(params), cache_(std::move(cache)) {}

EpisodeStart OraclePolicy::Start(const Trial& trial, std::uint64_t episode_seed) {
  if (cache_) {
    if (std::optional<EpisodeStart> found = cache_->Find(trial, episode_seed)) return *found;
  }
  EpisodeStart start = Search(trial, episode_seed);
  if (cache_) cache_->Insert(trial, episode_seed, start);
  return start;
}

std::vector<double> OraclePolicy::RadiusGrid(const Trial&) const {
  const FlightParams& f = world_.flight;
  std::vector<double> g;
  for (double r = f.radius_min_m; r <= f.radius_max_m + 1e-6; r += f.radius_step_m) g.push_back(r);
  return g;
}

std::vector<double> OraclePolicy::HeightGrid(const Trial& trial, int uav) const {
  // Heights reachable from the initial height by whole increments, inside the bounds.
  const FlightParams& f = world_.flight;
  const double h0 = trial.height_m[uav];
  const double lowest =
      h0 - std::floor((h0 - f.height_min_m) / f.height_step_m + 1e-9) * f.height_step_m;
  std::vector<double> g;
  for (double h = lowest; h <= f.height_max_m + 1e-6; h += f.height_step_m) g.push_back(h);
  return g;
}

double OraclePolicy::StaticEe(const Trial& trial, const std::vector<double>& radius_m,
                              const std::vector<double>& height_m) {
  StaticScorer scorer(world_, trial);
  scorer.Summarise(radius_m, height_m, 0);
  return scorer.Bits(0, radius_m[0], height_m[0]) / FleetEnergyJ(world_, radius_m);
}

EpisodeStart OraclePolicy::Search(const Trial& trial, std::uint64_t episode_seed) {
  const int u = trial.uavs();
  const FlightParams& f = world_.flight;
  const std::vector<double> radii = RadiusGrid(trial);
  std::vector<std::vector<double>> heights(u);
  for (int i = 0; i < u; ++i) heights[i] = HeightGrid(trial, i);
  StaticScorer scorer(world_, trial);

  struct Config {
    std::vector<double> r, h;
    double ee = -1.0;
  };
  std::vector<Config> starts(2);
  starts[0].r.assign(u, f.radius_min_m);
  starts[0].h = trial.height_m;
  const double es = EnergySavingRadiusM(trial, f);
  starts[1].r.assign(u, *std::min_element(radii.begin(), radii.end(), [&](double a, double b) {
                       return std::abs(a - es) < std::abs(b - es);
                     }));
  for (int i = 0; i < u; ++i) starts[1].h.push_back(heights[i].front());
  for (int k = 0; k < params_.restarts; ++k) {
    Rng rng(DeriveSeed(episode_seed, RngStream::kOracle, static_cast<std::uint64_t>(k)));
    Config c;
    for (int i = 0; i < u; ++i) {
      c.r.push_back(radii[UniformIndex(rng, radii.size())]);
      c.h.push_back(heights[i][UniformIndex(rng, heights[i].size())]);
    }
    starts.push_back(std::move(c));
  }

  Config best;
  for (Config c : starts) {
    for (int round = 0; round < params_.rounds; ++round) {
      bool improved = false;
      for (int i = 0; i < u; ++i) {
        scorer.Summarise(c.r, c.h, i);
        double energy_others =
            FleetEnergyJ(world_, c.r) -
            OptimalOrbitPowerW(c.r[i], world_.fixed_wing) * f.timestep_s * f.steps;
        auto score = [&](double r, double h) {
          return scorer.Bits(i, r, h) / (energy_others + OptimalOrbitPowerW(r, world_.fixed_wing) *
                                                             f.timestep_s * f.steps);
        };
        double best_ee = score(c.r[i], c.h[i]);
        double best_r = c.r[i], best_h = c.h[i];
        auto consider = [&](const std::vector<double>& rs, const std::vector<double>& hs) {
          bool moved = false;
          for (double r : rs) {
            for (double h : hs) {
              const double ee = score(r, h);
              if (ee > best_ee * (1.0 + 1e-12)) best_ee = ee, best_r = r, best_h = h, moved = true;
            }
          }
          return moved;
        };
        if (u <= params_.exhaustive_max_uavs) {
          consider(radii, heights[i]);
        } else {
          consider(Every(radii, params_.coarse_radius_step_m, f.radius_step_m),
                   Every(heights[i], params_.coarse_height_step_m, f.height_step_m));
          consider(Around(radii, best_r, params_.coarse_radius_step_m),
                   Around(heights[i], best_h, params_.coarse_height_step_m));
          if (params_.refine == OracleRefine::kClimb) {
            while (consider(Around(radii, best_r, f.radius_step_m),
                            Around(heights[i], best_h, f.height_step_m))) {
            }
          }
        }
        if (best_r != c.r[i] || best_h != c.h[i]) improved = true;
        c.r[i] = best_r;
        c.h[i] = best_h;
        c.ee = best_ee;
      }
      if (!improved || u <= params_.exhaustive_max_uavs) break;
    }
    if (c.ee > best.ee) best = c;
  }
  return {Airframe::kFixedWing, best.r, best.h};
}

void OraclePolicy::Act(const Environment&, std::span<int> actions) {
  std::fill(actions.begin(), actions.end(), kKeep);
}

}  // namespace fwuav
