// libFuzzer harness of the configuration loaders (src/config/config.h).
//
// Input: a document, optionally followed by "\n---\n" and `key=value` overrides, one a line
// (at most kMaxOverrides):
//
//   [flight]
//   steps = 10
//   ---
//   channel.bandwidth_hz=1e6
//   ddqn.trunk_layers=[32, 32]
//
// The document is given to LoadConfig as a TOML file (an in-memory file, see MemFile) with the
// overrides, the overrides alone are given to LoadConfig without a file, and the document is
// also parsed as JSON and, if it parses, given to ConfigFromJson. The seed corpus holds both
// TOML (ConfigToToml output) and JSON (ConfigToJson output) documents.
//
// Findings (abort):
//  - any exception other than ConfigError out of LoadConfig / ConfigFromJson / SetConfigValue /
//    GetConfigValue / ConfigToToml / ConfigToJson;
//  - a ConfigError message that does not start with "config: " or is not one line (the
//    documented contract; FWUAV_FUZZ_KNOWN_ISSUES=1 turns this check off);
//  - for an accepted configuration: ConfigToToml does not read back through LoadConfig to the
//    same values, ConfigToJson does not read back through ConfigFromJson to the same values, or
//    GetConfigValue of a key does not read back through SetConfigValue.
//
// Known issues (reported; tolerated with FWUAV_FUZZ_KNOWN_ISSUES=1): a key or `--set` text holding
// a newline or CR makes a multi-line message. Deeply nested JSON overflowing the stack in
// ConfigFromJson's error message needs inputs larger than libFuzzer's lengths; run_fuzzers.sh
// replays generated ones.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/config.h"
#include "fuzz_util.h"

namespace {

using fwuav::Config;
using fwuav::ConfigError;
using fwuav::fuzz::CheckMessage;
using fwuav::fuzz::Finding;
using fwuav::fuzz::MemFile;
using fwuav::fuzz::UnexpectedException;

constexpr std::size_t kMaxOverrides = 16;
constexpr std::string_view kSeparator = "\n---\n";

MemFile& TomlFile() {
  static MemFile file("fwuav_fuzz_config");
  return file;
}

MemFile& RoundTripFile() {
  static MemFile file("fwuav_fuzz_config_roundtrip");
  return file;
}

void ExpectSame(const Config& a, const Config& b, const char* what) {
  const nlohmann::json ja = fwuav::ConfigToJson(a);
  const nlohmann::json jb = fwuav::ConfigToJson(b);
  if (ja != jb)
    Finding(std::string(what) + " changed the configuration:\n" + ja.dump() + "\n" + jb.dump());
}

// Properties of a configuration that passed validation.
void CheckAccepted(const Config& config) {
  try {
    fwuav::ValidateConfig(config);
  } catch (const ConfigError& e) {
    Finding(std::string("an accepted configuration fails ValidateConfig: ") + e.what());
  }

  try {
    // Without its comment lines (static help text, covered by the seeds), which would otherwise
    // dominate the time of every accepted input.
    std::string toml;
    const std::string full = fwuav::ConfigToToml(config);
    for (std::size_t begin = 0; begin < full.size();) {
      std::size_t end = full.find('\n', begin);
      end = end == std::string::npos ? full.size() : end + 1;
      if (full[begin] != '#') toml.append(full, begin, end - begin);
      begin = end;
    }
    RoundTripFile().Write(toml);
    ExpectSame(config, fwuav::LoadConfig(RoundTripFile().path(), {}), "ConfigToToml -> LoadConfig");
  } catch (const ConfigError& e) {
    Finding(std::string("ConfigToToml output does not load: ") + e.what() + "\n" +
            fwuav::ConfigToToml(config));
  }

  try {
    ExpectSame(config, fwuav::ConfigFromJson(fwuav::ConfigToJson(config), "roundtrip.json"),
               "ConfigToJson -> ConfigFromJson");
  } catch (const ConfigError& e) {
    Finding(std::string("ConfigToJson output does not load: ") + e.what());
  }

  for (const std::string& key : fwuav::ConfigKeys()) {
    try {
      Config copy;
      const std::string text = fwuav::GetConfigValue(config, key);
      fwuav::SetConfigValue(copy, key, text);
      if (fwuav::GetConfigValue(copy, key) != text) {
        Finding("GetConfigValue -> SetConfigValue changed " + key + " = " + text + " into " +
                fwuav::GetConfigValue(copy, key));
      }
    } catch (const ConfigError& e) {
      Finding("GetConfigValue of " + key + " does not read back: " + e.what());
    }
  }
}

void TryLoad(const std::optional<std::string>& path, const std::vector<std::string>& overrides) {
  std::optional<Config> config;
  try {
    config = fwuav::LoadConfig(path, overrides);
  } catch (const ConfigError& e) {
    CheckMessage("LoadConfig", e.what(), "config: ");
    return;
  } catch (const std::exception& e) {
    UnexpectedException("LoadConfig", e);
  }
  try {
    CheckAccepted(*config);
  } catch (const std::exception& e) {
    UnexpectedException("a check of an accepted configuration", e);
  }
}

void TryJson(std::string_view document) {
  const nlohmann::json json =
      nlohmann::json::parse(document.begin(), document.end(), nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return;
  std::optional<Config> config;
  try {
    config = fwuav::ConfigFromJson(json, "fuzz.json");
  } catch (const ConfigError& e) {
    CheckMessage("ConfigFromJson", e.what(), "config: fuzz.json: ");
    return;
  } catch (const std::exception& e) {
    UnexpectedException("ConfigFromJson", e);
  }
  try {
    CheckAccepted(*config);
  } catch (const std::exception& e) {
    UnexpectedException("a check of an accepted configuration", e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t separator = input.find(kSeparator);
  const std::string_view document = input.substr(0, separator);
  std::vector<std::string> overrides;
  if (separator != std::string_view::npos) {
    std::string_view rest = input.substr(separator + kSeparator.size());
    while (!rest.empty() && overrides.size() < kMaxOverrides) {
      const std::size_t newline = rest.find('\n');
      overrides.emplace_back(rest.substr(0, newline));
      if (newline == std::string_view::npos) break;
      rest.remove_prefix(newline + 1);
    }
  }

  TomlFile().Write(document);
  TryLoad(TomlFile().path(), overrides);
  if (!overrides.empty()) TryLoad(std::nullopt, overrides);
  TryJson(document);
  return 0;
}
