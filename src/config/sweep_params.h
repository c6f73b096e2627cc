#ifndef FWUAV_CONFIG_SWEEP_PARAMS_H_
#define FWUAV_CONFIG_SWEEP_PARAMS_H_

// The parameters of `fwuav sweep` (model.md §8): the [sweep] section of the configuration
// (Config::sweep; keys, help and allowed values in config_registry.cc), and the fleet-size spec
// its `uavs` key and the --uavs option accept. Only the sweep reads them: train, simulate and
// evaluate skip a file's [sweep] table.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fwuav {

// Training seeds per fleet size a sweep may ask for (sweep.seeds, --seeds).
inline constexpr int kMaxSweepSeeds = 1000;

// The parameters that determine a sweep's results, with the rest of the Config (compared on
// resume). Defaults are model.md §8's protocol.
struct SweepParams {
  std::vector<int> uavs = {2, 4, 6, 8, 10, 12, 14, 16, 18, 20};  // fleet sizes, ascending
  int train_episodes = 500;
  int eval_episodes = 400;
  int seeds = 1;               // training seeds per fleet size
  std::uint64_t seed = 1;      // S
  int log_steps_uavs = 6;      // write steps.csv for this U's evaluation (0: none)
  int log_steps_episodes = 1;  // ... for its first this many evaluation episodes
  int oracle_trials = 0;       // evaluate the oracle on the first this many trials (0: none)
  // The learners trained and evaluated at every (U, seed): "ddqn" is the sweep's configuration
  // itself; any other entry is a preset name or a TOML file whose [ddqn] table is laid over it
  // (OverlayTable), e.g. "improved" (configs/improved.toml). Names (ddqn.name) must differ.
  std::vector<std::string> learners = {"ddqn"};
  // The named world (configs/worlds/NAME.toml, --world) laid over the configuration's [channel]
  // and [trial] tables when it was loaded; "" none. Its effect is in those tables: this records
  // the name (and a sweep in another world is another sweep).
  std::string world;
};

// Parses a fleet-size spec: `START:STOP:STEP` (STOP included), `START:STOP` (step 1), or a
// comma list `2,4,6` (any order, sorted). Sizes must be in [1, kMaxUavs] and distinct. On failure
// returns nullopt and sets `why`, e.g. "STOP 2 is below START 4".
std::optional<std::vector<int>> ParseFleetSpec(std::string_view spec, std::string& why);

// Checks a list of fleet sizes (at least one, each in [1, kMaxUavs], distinct) and sorts it. On
// failure returns nullopt and sets `why`, e.g. "fleet size 4 is repeated".
std::optional<std::vector<int>> CheckFleetSizes(const std::vector<long long>& sizes,
                                                std::string& why);

// ParseFleetSpec for the --uavs option: throws InputError naming the spec, e.g.
// "--uavs = '4:2': STOP 2 is below START 4".
std::vector<int> ParseUavsSpec(std::string_view spec);

}  // namespace fwuav

#endif  // FWUAV_CONFIG_SWEEP_PARAMS_H_
