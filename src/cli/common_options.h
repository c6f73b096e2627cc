#ifndef FWUAV_CLI_COMMON_OPTIONS_H_
#define FWUAV_CLI_COMMON_OPTIONS_H_

// What the commands share: the usage error, the integer options, and the options of every
// run-producing command (--config, --set, --seed, --steps, --out, --threads).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "config/config.h"
#include "sim/limits.h"  // the options' ranges
#include "util/errors.h"
#include "util/text.h"

namespace fwuav {

// Bad input found on the command line (exit 2).
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

// The value of integer option `name`: all of `text` a decimal integer in [lo, hi] (so within
// T's range: CLI11 would wrap "-1" or saturate 2^64 into a std::uint64_t), else a UsageError
// "NAME = 'TEXT': expected an integer in [LO, HI]".
template <typename T>
T IntegerOptionValue(const std::string& name, std::string_view text, T lo, T hi) {
  const std::optional<T> value = ParseInteger<T>(Trim(text));
  if (!value || *value < lo || *value > hi) {
    throw UsageError(name + " = '" + std::string(text) + "': expected an integer in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return *value;
}

// Declares integer option `name` on `cmd`, stored in `value` and checked by IntegerOptionValue
// while the command line is parsed (a bad value throws the UsageError out of CLI::App::parse).
// ->capture_default_str() shows `value`'s initial value in the help.
// V is T or std::optional<T> (an option without a default).
template <typename T, typename V>
CLI::Option* AddCheckedInteger(CLI::App& cmd, const std::string& name, V& value,
                               const std::string& help, T lo, T hi) {
  return cmd
      .add_option_function<std::string>(
          name,
          [&value, name, lo, hi](const std::string& text) {
            value = IntegerOptionValue<T>(name, text, lo, hi);
          },
          help)
      ->type_name("INT");
}
template <typename T>
CLI::Option* AddIntegerOption(CLI::App& cmd, const std::string& name, T& value,
                              const std::string& help, T lo, T hi) {
  return AddCheckedInteger(cmd, name, value, help, lo, hi)->default_function([&value] {
    return std::to_string(value);
  });
}
template <typename T>
CLI::Option* AddIntegerOption(CLI::App& cmd, const std::string& name, std::optional<T>& value,
                              const std::string& help, T lo, T hi) {
  return AddCheckedInteger(cmd, name, value, help, lo, hi);
}

// Options every run-producing command shares.
struct CommonOptions {
  std::optional<std::string> config_path;
  std::optional<std::string> preset;
  std::optional<std::string> world;  // --world NAME: configs/worlds/NAME.toml (or a FILE.toml)
  std::vector<std::string> overrides;
  std::uint64_t seed = 1;
  std::optional<int> steps;
  std::string out;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

void AddCommonOptions(CLI::App& cmd, CommonOptions& o);

// The --set overrides, with --steps as flight.steps last.
std::vector<std::string> Overrides(const CommonOptions& o);

// The text of --world's help: the named worlds and what a world is.
std::string WorldHelp();

// The run's configuration: defaults <- --preset or --config file <- --world <- --set <- --steps.
// A preset
// (configs/NAME.toml) or a preset file given to --config may hold a [sweep] table: the run
// commands ignore it (it is `fwuav sweep`'s).
Config BuildConfig(const CommonOptions& o);

// The world a run records in its config.json ("run": {"world": ...}): --world's name, "" none.
inline std::string WorldName(const CommonOptions& o) { return o.world.value_or(""); }

// Whether --preset or --config was given.
inline bool HasConfigSource(const CommonOptions& o) { return o.config_path || o.preset; }

}  // namespace fwuav

#endif  // FWUAV_CLI_COMMON_OPTIONS_H_
