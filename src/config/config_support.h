#ifndef FWUAV_CONFIG_CONFIG_SUPPORT_H_
#define FWUAV_CONFIG_CONFIG_SUPPORT_H_

// What the configuration's readers and writers share (internal to src/config): the error
// messages and storing a value through the registry.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "config/config.h"
#include "config/config_registry.h"

namespace fwuav::config_internal {

// Throws ConfigError("config: " + message).
[[noreturn]] void Fail(const std::string& message);

// 'text', made one line.
std::string Quoted(std::string_view text);

// The registry entry of `key`, else Fail: "WHERE unknown key 'KEY' (did you mean ...)".
const ConfigEntry& EntryOrFail(std::string_view key, const std::string& where = "");

// Fail: "WHERE unknown section 'NAME' (did you mean ...)".
[[noreturn]] void FailUnknownSection(std::string_view name, const std::string& where = "");

// n as an int, or nullopt outside int's range.
std::optional<int> NarrowToInt(std::int64_t n);

// Stores `value` in `config`; an enum option's unknown name is refused here (Fail naming WHERE,
// the key and the value), since the enum cannot hold it for ValidateConfig to see.
void Assign(const ConfigEntry& entry, Config& config, const Value& value, const std::string& where);

// "key = value" for messages (strings quoted).
std::string Show(const Config& config, std::string_view key);

}  // namespace fwuav::config_internal

#endif  // FWUAV_CONFIG_CONFIG_SUPPORT_H_
