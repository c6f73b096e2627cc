#ifndef FWUAV_AGENTS_ORACLE_H_
#define FWUAV_AGENTS_ORACLE_H_

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "agents/oracle_params.h"
#include "agents/policy.h"
#include "sim/environment.h"

namespace fwuav {

// A centralised reference for static orbits (beyond the paper): knowing the whole trial,
// it picks one radius and height per UAV on the action grid (r_min + k r_inc, h_0 + k h_inc,
// inside the bounds) maximising the episode's EE_tot, then flies them from t = 1 without
// changing them. Search: coordinate ascent over UAVs from two starts (the min-radius orbit at
// the initial height; the energy-saving radius at h_min) and `restarts` random ones (every UAV
// on a grid point drawn from the episode seed's oracle stream), each UAV's update a coarse grid
// then a refinement on the r_inc/h_inc grid around the best coarse point (`refine`), for at
// most `rounds` passes, stopping when no UAV moves; the best end point of all starts wins. For
// U <= exhaustive_max_uavs every grid point is tried, which is exact. A candidate
// is scored over the whole episode against the other UAVs' fixed orbits with the channel model
// of model.md §3 (same kernel as the Environment). Coordinate ascent finds a local optimum of the
// joint problem: the result is a lower bound on the best static orbits, not a certificate.
// Cost per trial ~ (2 + restarts) * rounds * U * (coarse + fine candidates) * T * N link
// evaluations.
//
// The search is a pure function of (world, params, trial, episode seed) and costs seconds to
// minutes per trial, and wherever the oracle runs oracle-transit runs the same search on the same
// trial: policies made with one OracleSearchCache (one configuration: BaselineFactory) share
// their results, so each trial is searched once.
class OracleSearchCache {
 public:
  std::optional<EpisodeStart> Find(const Trial& trial, std::uint64_t episode_seed) const;
  void Insert(const Trial& trial, std::uint64_t episode_seed, const EpisodeStart& start);

 private:
  struct Entry {
    Trial trial;
    std::uint64_t episode_seed;
    EpisodeStart start;
  };
  static constexpr std::size_t kEntries = 16;  // a few trials per worker thread
  mutable std::mutex mutex_;
  std::deque<Entry> entries_;
};

class OraclePolicy : public Policy {
 public:
  // `cache`: shared with the other oracle policies of the same world and params (or none).
  explicit OraclePolicy(const WorldParams& world, const OracleParams& params = {},
                        std::shared_ptr<OracleSearchCache> cache = nullptr);
  std::string name() const override { return "oracle"; }
  EpisodeStart Start(const Trial& trial, std::uint64_t episode_seed) override;
  void Act(const Environment& env, std::span<int> actions) override;

  // EE_tot [bits/J] of flying static orbits (radius_m[i], height_m[i]) on `trial`, as the
  // search scores it.
  double StaticEe(const Trial& trial, const std::vector<double>& radius_m,
                  const std::vector<double>& height_m);

  // The grid of candidate radii and heights for a trial.
  std::vector<double> RadiusGrid(const Trial& trial) const;
  std::vector<double> HeightGrid(const Trial& trial, int uav) const;

 private:
  EpisodeStart Search(const Trial& trial, std::uint64_t episode_seed);

  WorldParams world_;
  OracleParams params_;
  std::shared_ptr<OracleSearchCache> cache_;
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_ORACLE_H_
