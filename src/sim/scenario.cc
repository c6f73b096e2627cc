#include "sim/scenario.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "sim/limits.h"
#include "util/files.h"
#include "util/rng.h"

namespace fwuav {

namespace {

using nlohmann::json;

// sim/limits.h's caps keep a hostile file from asking for unbounded work (the neighbour search
// is quadratic in the UAVs, each step is UAVs x users links); the CLI's --uavs has the same cap.

class Parser {
 public:
  Parser(std::string source, const FlightParams& flight)
      : source_(std::move(source)), flight_(flight) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw ScenarioError("scenario " + source_ + ": " + path + ": " + what);
  }

  // `value` as compact JSON, cut to 60 characters. Written out level by level with a depth cap
  // rather than by json::dump, whose recursion a hostile file nesting arrays 100000 deep would
  // take past the end of the stack.
  static std::string Show(const json& value) {
    std::string s;
    AppendShort(value, 0, s);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
  }

  static void AppendShort(const json& value, int depth, std::string& out) {
    if (!value.is_structured()) {
      out += value.dump();
      return;
    }
    const bool array = value.is_array();
    if (depth >= 8) {
      out += array ? "[...]" : "{...}";
      return;
    }
    out += array ? '[' : '{';
    for (auto it = value.begin(); it != value.end() && out.size() <= 60; ++it) {
      if (it != value.begin()) out += ',';
      if (!array) out += json(it.key()).dump() + ':';
      AppendShort(*it, depth + 1, out);
    }
    out += array ? ']' : '}';
  }

  double Number(const json& v, const std::string& path, double lo, double hi) const {
    if (!v.is_number()) Fail(path, "expected a number, got " + Show(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "not a finite number: " + Show(v));
    if (x < lo || x > hi) {
      std::ostringstream os;
      os.precision(12);
      os << "= " << x << " outside [" << lo << ", " << hi << "]";
      Fail(path, os.str());
    }
    return x;
  }

  void Point(const json& v, const std::string& path, double area, double& x, double& y) const {
    if (!v.is_array() || v.size() != 2) Fail(path, "expected [x, y], got " + Show(v));
    x = Number(v[0], path + "[0]", 0.0, area);
    y = Number(v[1], path + "[1]", 0.0, area);
  }

  void OnlyKeys(const json& obj, const std::string& path,
                const std::set<std::string>& allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (!allowed.count(it.key())) Fail(path, "unknown key '" + it.key() + "'");
    }
  }

  Trial Parse(const json& root, const TrialParams& trial_params) const {
    constexpr double kInf = std::numeric_limits<double>::max();
    if (!root.is_object()) Fail("(top level)", "expected a JSON object");
    OnlyKeys(root, "(top level)", {"area_m", "users", "uavs", "channel_seed"});
    for (const char* key : {"area_m", "users", "uavs"}) {
      if (!root.contains(key)) Fail(key, "missing");
    }
    Trial t;
    t.area_m = Number(root["area_m"], "area_m", 0.0, kInf);
    if (t.area_m <= 0.0) Fail("area_m", "must be > 0");
    const json& users = root["users"];
    if (!users.is_array()) Fail("users", "expected an array of [x, y]");
    if (users.empty()) Fail("users", "no users: a scenario needs at least one");
    if (users.size() > kMaxScenarioUsers) {
      Fail("users",
           std::to_string(users.size()) + " users: at most " + std::to_string(kMaxScenarioUsers));
    }
    for (std::size_t j = 0; j < users.size(); ++j) {
      double x, y;
      Point(users[j], "users[" + std::to_string(j) + "]", t.area_m, x, y);
      t.user_x_m.push_back(x);
      t.user_y_m.push_back(y);
    }
    const json& uavs = root["uavs"];
    if (!uavs.is_array()) Fail("uavs", "expected an array of objects");
    if (uavs.empty()) Fail("uavs", "no UAVs: a scenario needs at least one");
    if (uavs.size() > static_cast<std::size_t>(kMaxUavs)) {
      Fail("uavs", std::to_string(uavs.size()) + " UAVs: at most " + std::to_string(kMaxUavs));
    }
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      const std::string path = "uavs[" + std::to_string(i) + "]";
      const json& uav = uavs[i];
      if (!uav.is_object()) Fail(path, "expected an object, got " + Show(uav));
      OnlyKeys(uav, path, {"center", "phase_rad", "radius_m", "height_m"});
      if (!uav.contains("center")) Fail(path + ".center", "missing");
      double x, y;
      Point(uav["center"], path + ".center", t.area_m, x, y);
      t.center_x_m.push_back(x);
      t.center_y_m.push_back(y);
      t.phase_rad.push_back(uav.contains("phase_rad")
                                ? Number(uav["phase_rad"], path + ".phase_rad", -kInf, kInf)
                                : 0.0);
      t.radius_m.push_back(uav.contains("radius_m")
                               ? Number(uav["radius_m"], path + ".radius_m", flight_.radius_min_m,
                                        flight_.radius_max_m)
                               : flight_.radius_min_m);
      t.height_m.push_back(uav.contains("height_m")
                               ? Number(uav["height_m"], path + ".height_m", flight_.height_min_m,
                                        flight_.height_max_m)
                               : flight_.initial_height_m);
    }
    t.neighbours = NearestNeighbours(t.center_x_m, t.center_y_m, trial_params.neighbours);
    // The key of channel.los = sampled (model.md §11): optional, an integer in [0, 2^64); by
    // default the one of run seed 0's episode 0.
    t.channel_seed = DeriveSeed(0, RngStream::kChannel, 0);
    if (root.contains("channel_seed")) {
      const json& seed = root["channel_seed"];
      if (!seed.is_number_unsigned() &&
          !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0)) {
        Fail("channel_seed", "expected an integer in [0, 2^64), got " + Show(seed));
      }
      t.channel_seed = seed.get<std::uint64_t>();
    }
    return t;
  }

 private:
  std::string source_;
  const FlightParams& flight_;
};

}  // namespace

Trial ParseScenario(const std::string& json_text, const std::string& source_name,
                    const FlightParams& flight, const TrialParams& trial_params) {
  Parser parser(source_name, flight);
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    // e.byte is the position of the error; keep the message on one line.
    parser.Fail("byte " + std::to_string(e.byte), "malformed JSON");
  } catch (const json::exception& e) {
    // e.g. out_of_range 406: a number too large for a double ("1e400").
    parser.Fail("(parse)", std::string("malformed JSON: ") + e.what());
  }
  return parser.Parse(root, trial_params);
}

Trial LoadScenario(const std::string& path, const FlightParams& flight,
                   const TrialParams& trial_params) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const ReadError& e) {
    throw ScenarioError(std::string("scenario: ") + e.what());
  }
  return ParseScenario(text, path, flight, trial_params);
}

}  // namespace fwuav
