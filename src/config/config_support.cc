#include "config/config_support.h"

#include <climits>

namespace fwuav::config_internal {

[[noreturn]] void Fail(const std::string& message) { throw ConfigError("config: " + message); }

std::string Quoted(std::string_view text) {
  // Appended, not "'" + OneLine(...) + "'": GCC 12 flags that form with a -Wrestrict false
  // positive.
  std::string out(1, '\'');
  out += OneLine(std::string(text));
  out += '\'';
  return out;
}

const ConfigEntry& EntryOrFail(std::string_view key, const std::string& where) {
  const ConfigEntry* entry = FindEntry(key);
  if (entry == nullptr) {
    Fail(where + "unknown key " + Quoted(key) + config_internal::SuggestKey(key));
  }
  return *entry;
}

[[noreturn]] void FailUnknownSection(std::string_view name, const std::string& where) {
  Fail(where + "unknown section " + Quoted(name) + config_internal::SuggestSection(name));
}

std::optional<int> NarrowToInt(std::int64_t n) {
  if (n < INT_MIN || n > INT_MAX) return std::nullopt;
  return static_cast<int>(n);
}

void Assign(const ConfigEntry& entry, Config& config, const Value& value,
            const std::string& where) {
  if (entry.check_when_set && !entry.rule.allows(value)) {
    const std::string* name = std::get_if<std::string>(&value);
    Fail(where + entry.key + " = " + Quoted(FormatValue(value)) + ": must be " + entry.rule.text +
         (name != nullptr ? SuggestChoice(entry, *name) : ""));
  }
  entry.set(config, value);
}

std::string Show(const Config& config, std::string_view key) {
  const std::string value = GetConfigValue(config, key);
  const ValueType type = EntryOrFail(key).type;
  const bool is_string = type == ValueType::kString || type == ValueType::kStringList;
  return std::string(key) + " = " + (is_string ? Quoted(value) : value);
}

}  // namespace fwuav::config_internal
