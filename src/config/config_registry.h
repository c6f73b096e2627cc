#ifndef FWUAV_CONFIG_CONFIG_REGISTRY_H_
#define FWUAV_CONFIG_CONFIG_REGISTRY_H_

// The table of configuration keys (internal to src/config). Each entry knows its section and
// name, its value type, how to read and write it in a Config, a one-line help with the unit,
// and the range its value must lie in. Adding a parameter = adding one line to the table in
// config_registry.cc; adding a section = one more SectionBuilder block there (and the member
// in Config).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "config/config.h"

namespace fwuav::config_internal {

// The kinds of value a key can hold. The order matches the alternatives of Value; the last,
// kFleet (fleet sizes: sweep.uavs), holds a std::vector<int> like kIntList but also reads a spec
// string "2:20:2" or "2,4,6" (ParseFleetSpec), and its lists come out sorted.
enum class ValueType { kDouble, kInt, kBool, kString, kIntList, kUint64, kStringList, kFleet };

using Value = std::variant<double, int, bool, std::string, std::vector<int>, std::uint64_t,
                           std::vector<std::string>>;

// "number", "integer", "bool", "string", "int list", "uint64", "string list", "fleet sizes".
std::string_view TypeName(ValueType type);

// The allowed values of one key, checked by ValidateConfig.
struct Rule {
  std::function<bool(const Value&)> allows;
  std::string text;  // what the rule demands, e.g. "> 0", "in [0, 1]", "one of mse, huber"
};

struct ConfigEntry {
  std::string section;  // e.g. "channel"
  std::string name;     // e.g. "bandwidth_hz"
  std::string key;      // section + "." + name
  ValueType type;
  std::string help;  // one line, with the unit in brackets
  Rule rule;
  std::function<Value(const Config&)> get;
  std::function<void(Config&, const Value&)> set;  // the Value holds the alternative `type`
  // Enum options: a value outside the rule cannot be stored, so it is refused when set.
  bool check_when_set = false;
  // Enum options: the names written back, from which a refused value's "did you mean" comes.
  std::vector<std::string> choices;
};

struct SectionInfo {
  std::string name;
  std::string help;
};

// All keys, in declaration order (grouped by section).
const std::vector<ConfigEntry>& Entries();

// All sections, in declaration order.
const std::vector<SectionInfo>& Sections();

// The entry of `key` ("section.name"), or nullptr.
const ConfigEntry* FindEntry(std::string_view key);

bool IsSection(std::string_view name);

// " (did you mean 'x'?)" naming the closest known key / section when one is close enough,
// else "".
std::string SuggestKey(std::string_view key);
std::string SuggestSection(std::string_view name);
// The same for a value of an enum option among `entry.choices` ("" for other keys).
std::string SuggestChoice(const ConfigEntry& entry, std::string_view value);

// Parses the textual form of a value of `type` (the syntax of `--set`). On failure returns
// nullopt and sets `problem` to what was expected, e.g. "expected a number".
std::optional<Value> ParseValue(ValueType type, std::string_view text, std::string& problem);

// The textual form ParseValue accepts: shortest exact numbers ("2e7", "0.2", "1.0"),
// "true"/"false", raw strings, integer lists (and fleet sizes) as "[64, 64]", string lists as
// "ddqn,improved".
std::string FormatValue(const Value& value);

// The value as a TOML literal (strings quoted and escaped; a uint64 beyond TOML's 64-bit signed
// integers as a quoted string, which a kUint64 key reads back).
std::string FormatTomlValue(const Value& value);

}  // namespace fwuav::config_internal

#endif  // FWUAV_CONFIG_CONFIG_REGISTRY_H_
