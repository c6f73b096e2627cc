#ifndef FWUAV_AGENTS_ORACLE_TRANSIT_H_
#define FWUAV_AGENTS_ORACLE_TRANSIT_H_

#include <string>
#include <string_view>
#include <vector>

#include "agents/oracle.h"
#include "agents/policy.h"
#include "sim/environment.h"

namespace fwuav {

// The oracle strategies: "oracle" (its orbits from t = 1) and "oracle-transit" (flown there from
// the common start). They run together wherever the oracle runs (--oracle-trials, sweeps).
inline const std::vector<std::string>& OracleNames() {
  static const std::vector<std::string> names = {"oracle", "oracle-transit"};
  return names;
}
inline bool IsOracle(std::string_view name) { return name == "oracle" || name == "oracle-transit"; }

// The oracle's orbits, reached the way a learner must reach them (beyond the paper): every UAV
// starts where every other strategy starts (the trial's radius, r_min, and the initial height)
// and flies to the orbit the oracle chose for it under the DDQN's action rules (one r_inc or
// h_inc increment per timestep, one of radius or height per action): radius first, then height,
// then held. A fixed rule, so a reachable reference for learners: the transit costs what it
// costs any strategy that starts at r_min. Its search is the oracle's (same cost per trial).
class OracleTransitPolicy : public Policy {
 public:
  explicit OracleTransitPolicy(const WorldParams& world, const OracleParams& params = {},
                               std::shared_ptr<OracleSearchCache> cache = nullptr);
  std::string name() const override { return "oracle-transit"; }
  EpisodeStart Start(const Trial& trial, std::uint64_t episode_seed) override;
  void Act(const Environment& env, std::span<int> actions) override;

  // The orbit each UAV is flying to on the current episode (after Start).
  const std::vector<double>& target_radius_m() const { return target_radius_m_; }
  const std::vector<double>& target_height_m() const { return target_height_m_; }

 private:
  FlightParams flight_;
  OraclePolicy oracle_;
  std::vector<double> target_radius_m_, target_height_m_;
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_ORACLE_TRANSIT_H_
