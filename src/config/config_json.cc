// config.json: the configuration as JSON (ConfigToJson) and back, strictly (ConfigFromJson).
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "config/config.h"
#include "config/config_registry.h"
#include "config/config_support.h"

namespace fwuav {
namespace {

using config_internal::Assign;
using config_internal::ConfigEntry;
using config_internal::Entries;
using config_internal::EntryOrFail;
using config_internal::Fail;
using config_internal::FailUnknownSection;
using config_internal::NarrowToInt;
using config_internal::Quoted;
using config_internal::Sections;
using config_internal::Value;
using config_internal::ValueType;

// A value of `type` out of a JSON document: nullopt with `problem` set on a type mismatch.
std::optional<Value> FromJson(ValueType type, const nlohmann::json& json, std::string& problem) {
  switch (type) {
    case ValueType::kDouble:
      if (json.is_number_integer() || json.is_number_float()) {
        const double x = json.get<double>();
        if (std::isfinite(x)) return Value(x);
        problem = "expected a finite number";
        return std::nullopt;
      }
      problem = "expected a number";
      return std::nullopt;
    case ValueType::kInt:
    case ValueType::kIntList:
    case ValueType::kFleet: {
      const auto to_int = [](const nlohmann::json& j) -> std::optional<int> {
        if (j.is_number_unsigned()) {
          const auto n = j.get<std::uint64_t>();
          if (n > static_cast<std::uint64_t>(INT_MAX)) return std::nullopt;
          return static_cast<int>(n);
        }
        if (j.is_number_integer()) return NarrowToInt(j.get<std::int64_t>());
        return std::nullopt;
      };
      if (type == ValueType::kInt) {
        if (std::optional<int> n = to_int(json)) return Value(std::in_place_type<int>, *n);
        problem = "expected an integer";
        return std::nullopt;
      }
      if (type == ValueType::kFleet) {
        // As ConfigToJson writes it (an array), or a spec string like the TOML form.
        std::optional<std::vector<int>> sizes;
        if (json.is_string()) {
          sizes = ParseFleetSpec(json.get<std::string>(), problem);
        } else if (json.is_array()) {
          std::vector<long long> values;
          for (const nlohmann::json& element : json) {
            std::optional<int> n = to_int(element);
            if (!n) {
              problem = "expected an array of integers";
              return std::nullopt;
            }
            values.push_back(*n);
          }
          sizes = CheckFleetSizes(values, problem);
        } else {
          problem = "expected an array of integers or a spec like \"2:20:2\"";
        }
        if (!sizes) return std::nullopt;
        return Value(std::move(*sizes));
      }
      problem = "expected an array of integers";
      if (!json.is_array()) return std::nullopt;
      std::vector<int> values;
      for (const nlohmann::json& element : json) {
        std::optional<int> n = to_int(element);
        if (!n) return std::nullopt;
        values.push_back(*n);
      }
      return Value(std::move(values));
    }
    case ValueType::kUint64:
      if (json.is_number_unsigned()) return Value(json.get<std::uint64_t>());
      if (json.is_number_integer() && json.get<std::int64_t>() >= 0) {
        return Value(static_cast<std::uint64_t>(json.get<std::int64_t>()));
      }
      problem = "expected a non-negative integer";
      return std::nullopt;
    case ValueType::kStringList: {
      problem = "expected an array of strings";
      if (!json.is_array()) return std::nullopt;
      std::vector<std::string> values;
      for (const nlohmann::json& element : json) {
        if (!element.is_string()) return std::nullopt;
        values.push_back(element.get<std::string>());
      }
      return Value(std::move(values));
    }
    case ValueType::kBool:
      if (json.is_boolean()) return Value(json.get<bool>());
      problem = "expected true or false";
      return std::nullopt;
    case ValueType::kString:
      if (json.is_string()) return Value(json.get<std::string>());
      // A bool reads as its name, for enum options that were bools (their aliases decide).
      if (json.is_boolean()) return Value(std::string(json.get<bool>() ? "true" : "false"));
      problem = "expected a string";
      return std::nullopt;
  }
  return std::nullopt;
}

// Compact JSON of a value for a message, at most 8 levels deep (deeper ones as [...]): written out
// level by level rather than by json::dump, whose recursion a hostile document nesting arrays
// 100000 deep (e.g. the "config" metadata of a checkpoint) would take past the end of the stack.
void AppendJsonText(const nlohmann::json& json, int depth, std::string& out) {
  if (!json.is_structured()) {
    out += json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return;
  }
  const bool array = json.is_array();
  if (depth >= 8) {
    out += array ? "[...]" : "{...}";
    return;
  }
  out += array ? '[' : '{';
  for (auto it = json.begin(); it != json.end(); ++it) {
    if (it != json.begin()) out += ',';
    if (!array) {
      out +=
          nlohmann::json(it.key()).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      out += ':';
    }
    AppendJsonText(*it, depth + 1, out);
  }
  out += array ? ']' : '}';
}

std::string JsonText(const nlohmann::json& json) {
  std::string out;
  AppendJsonText(json, 0, out);
  return out;
}

nlohmann::json ToJson(const Value& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

}  // namespace

nlohmann::json ConfigToJson(const Config& config) {
  nlohmann::json json = nlohmann::json::object();
  for (const config_internal::SectionInfo& section : Sections()) {
    json[section.name] = nlohmann::json::object();
  }
  for (const ConfigEntry& entry : Entries()) {
    json[entry.section][entry.name] = ToJson(entry.get(config));
  }
  return json;
}

Config ConfigFromJson(const nlohmann::json& json, std::string_view source) {
  const std::string where = source.empty() ? "" : std::string(source) + ": ";
  if (!json.is_object()) Fail(where + "expected an object of sections, got " + JsonText(json));
  Config config;
  for (const auto& [section, members] : json.items()) {
    if (!config_internal::IsSection(section)) FailUnknownSection(section, where);
    if (!members.is_object()) {
      Fail(where + Quoted(section) + " must be an object, not " + JsonText(members));
    }
    for (const auto& [name, value] : members.items()) {
      const ConfigEntry& entry = EntryOrFail(section + "." + name, where);
      std::string problem;
      const std::optional<Value> parsed = FromJson(entry.type, value, problem);
      if (!parsed) Fail(where + entry.key + " = " + JsonText(value) + ": " + problem);
      Assign(entry, config, *parsed, where);
    }
  }
  try {
    ValidateConfig(config);
  } catch (const ConfigError& error) {
    if (where.empty()) throw;
    const std::string message = error.what();
    throw ConfigError("config: " + where + message.substr(std::strlen("config: ")));
  }
  return config;
}

}  // namespace fwuav
