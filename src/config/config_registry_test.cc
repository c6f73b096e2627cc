#include "config/config_registry.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "util/text.h"

namespace fwuav::config_internal {
namespace {

TEST(ConfigRegistryTest, KeysAreUniqueAndWellFormed) {
  std::set<std::string> keys;
  for (const ConfigEntry& entry : Entries()) {
    EXPECT_TRUE(keys.insert(entry.key).second) << "duplicate key " << entry.key;
    EXPECT_EQ(entry.key, entry.section + "." + entry.name);
    EXPECT_TRUE(IsSection(entry.section)) << entry.key;
    EXPECT_FALSE(entry.help.empty()) << entry.key;
    EXPECT_NE(entry.help.find('['), std::string::npos) << entry.key << ": help names no unit";
  }
  EXPECT_EQ(Sections().size(), 9u);
  // 75 + trial.users, cluster_density/sigma, sweep.world; + channel.model, environment, antenna,
  // carrier_ghz, los, decorrelation_m.
  EXPECT_EQ(Entries().size(), 85u);
}

TEST(ConfigRegistryTest, EveryDefaultSatisfiesItsRule) {
  const Config defaults;
  for (const ConfigEntry& entry : Entries()) {
    EXPECT_TRUE(entry.rule.allows(entry.get(defaults))) << entry.key;
  }
}

TEST(ConfigRegistryTest, GetAndSetReachTheMember) {
  Config config;
  const ConfigEntry* entry = FindEntry("channel.bandwidth_hz");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->type, ValueType::kDouble);
  entry->set(config, Value(5e6));
  EXPECT_EQ(config.channel.bandwidth_hz, 5e6);
  EXPECT_EQ(std::get<double>(entry->get(config)), 5e6);
  EXPECT_EQ(FindEntry("ddqn.trunk_layers")->type, ValueType::kIntList);
  EXPECT_EQ(FindEntry("flight.steps")->type, ValueType::kInt);
  EXPECT_EQ(FindEntry("ddqn.loss")->type, ValueType::kString);
  EXPECT_EQ(FindEntry("ddqn.relu_stream_outputs")->type, ValueType::kBool);
  EXPECT_EQ(FindEntry("channel.nope"), nullptr);
  EXPECT_EQ(FindEntry("sweep.uavs")->type, ValueType::kFleet);
  EXPECT_EQ(FindEntry("sweep.seed")->type, ValueType::kUint64);
  EXPECT_EQ(FindEntry("sweep.learners")->type, ValueType::kStringList);
  EXPECT_EQ(FindEntry("sweep.train_episodes")->type, ValueType::kInt);
}

TEST(ConfigRegistryTest, ParsesFleetSizesSeedsAndNames) {
  std::string problem;
  EXPECT_EQ(std::get<std::vector<int>>(*ParseValue(ValueType::kFleet, "2:8:2", problem)),
            (std::vector<int>{2, 4, 6, 8}));
  EXPECT_EQ(std::get<std::vector<int>>(*ParseValue(ValueType::kFleet, "[6, 2]", problem)),
            (std::vector<int>{2, 6}));
  EXPECT_FALSE(ParseValue(ValueType::kFleet, "4:2", problem));
  EXPECT_EQ(problem, "STOP 2 is below START 4");
  EXPECT_EQ(
      std::get<std::uint64_t>(*ParseValue(ValueType::kUint64, "18446744073709551615", problem)),
      18446744073709551615u);
  EXPECT_FALSE(ParseValue(ValueType::kUint64, "18446744073709551616", problem));
  EXPECT_FALSE(ParseValue(ValueType::kUint64, "-1", problem));
  EXPECT_EQ(
      std::get<std::vector<std::string>>(*ParseValue(ValueType::kStringList, " a , b", problem)),
      (std::vector<std::string>{"a", "b"}));
  EXPECT_FALSE(ParseValue(ValueType::kStringList, "", problem));
  EXPECT_EQ(FormatValue(Value(std::vector<std::string>{"a", "b"})), "a,b");
  EXPECT_EQ(FormatTomlValue(Value(std::vector<std::string>{"a", "b"})), "[\"a\", \"b\"]");
  EXPECT_EQ(FormatTomlValue(Value(std::uint64_t{7})), "7");
}

TEST(ConfigRegistryTest, ParsesNumbers) {
  std::string problem;
  EXPECT_EQ(std::get<double>(*ParseValue(ValueType::kDouble, "10e6", problem)), 10e6);
  EXPECT_EQ(std::get<double>(*ParseValue(ValueType::kDouble, "1e-3", problem)), 1e-3);
  EXPECT_EQ(std::get<double>(*ParseValue(ValueType::kDouble, " -38.4 ", problem)), -38.4);
  EXPECT_EQ(std::get<double>(*ParseValue(ValueType::kDouble, "+2", problem)), 2.0);
  EXPECT_EQ(std::get<double>(*ParseValue(ValueType::kDouble, ".5", problem)), 0.5);
  for (const char* bad : {"abc", "", "1.5x", "0x10", "1,5", "+-1"}) {
    EXPECT_FALSE(ParseValue(ValueType::kDouble, bad, problem)) << bad;
    EXPECT_EQ(problem, "expected a number") << bad;
  }
  for (const char* bad : {"nan", "inf", "-inf", "infinity"}) {
    EXPECT_FALSE(ParseValue(ValueType::kDouble, bad, problem)) << bad;
    EXPECT_EQ(problem, "expected a finite number") << bad;
  }
  EXPECT_FALSE(ParseValue(ValueType::kDouble, "1e400", problem));  // overflows a double
}

TEST(ConfigRegistryTest, ParsesIntegers) {
  std::string problem;
  EXPECT_EQ(std::get<int>(*ParseValue(ValueType::kInt, "250", problem)), 250);
  EXPECT_EQ(std::get<int>(*ParseValue(ValueType::kInt, "-3", problem)), -3);
  EXPECT_EQ(std::get<int>(*ParseValue(ValueType::kInt, "+7", problem)), 7);
  for (const char* bad : {"2.5", "1e3", "abc", "", "3 4", "-"}) {
    EXPECT_FALSE(ParseValue(ValueType::kInt, bad, problem)) << bad;
    EXPECT_EQ(problem, "expected an integer") << bad;
  }
  // INT_MAX = 2147483647: one more, or a number no integer type holds, is out of range.
  for (const char* big : {"2147483648", "-2147483649", "99999999999999999999999"}) {
    EXPECT_FALSE(ParseValue(ValueType::kInt, big, problem)) << big;
    EXPECT_EQ(problem, "integer out of range") << big;
  }
}

TEST(ConfigRegistryTest, ParsesBoolsStringsAndLists) {
  std::string problem;
  EXPECT_TRUE(std::get<bool>(*ParseValue(ValueType::kBool, "true", problem)));
  EXPECT_FALSE(std::get<bool>(*ParseValue(ValueType::kBool, "false", problem)));
  EXPECT_FALSE(ParseValue(ValueType::kBool, "1", problem));
  EXPECT_FALSE(ParseValue(ValueType::kBool, "True", problem));
  EXPECT_EQ(std::get<std::string>(*ParseValue(ValueType::kString, "huber", problem)), "huber");

  const std::vector<int> three = {64, 32, 16};
  EXPECT_EQ(std::get<std::vector<int>>(*ParseValue(ValueType::kIntList, "64,32,16", problem)),
            three);
  EXPECT_EQ(std::get<std::vector<int>>(*ParseValue(ValueType::kIntList, "[64, 32, 16]", problem)),
            three);
  EXPECT_EQ(std::get<std::vector<int>>(*ParseValue(ValueType::kIntList, "8", problem)),
            std::vector<int>{8});
  EXPECT_TRUE(std::get<std::vector<int>>(*ParseValue(ValueType::kIntList, "[]", problem)).empty());
  for (const char* bad : {"64,,64", "[64", "64,x", "64;64", "[64,]", "2.5"}) {
    EXPECT_FALSE(ParseValue(ValueType::kIntList, bad, problem)) << bad;
  }
}

TEST(ConfigRegistryTest, FormatsDoublesShortAndExact) {
  EXPECT_EQ(ShortestDouble(20e6), "2e7");
  EXPECT_EQ(ShortestDouble(5e-5), "5e-5");
  EXPECT_EQ(ShortestDouble(8e-13), "8e-13");
  EXPECT_EQ(ShortestDouble(0.2), "0.2");
  EXPECT_EQ(ShortestDouble(1.0), "1.0");
  EXPECT_EQ(ShortestDouble(2250.0), "2250.0");
  EXPECT_EQ(ShortestDouble(-38.4), "-38.4");
  for (const double x : {0.1 + 0.2, 1.0 / 3.0, 9.26e-4, 0.99995, 1e300, -1e-300, 123456789.0}) {
    EXPECT_EQ(std::strtod(ShortestDouble(x).c_str(), nullptr), x) << ShortestDouble(x);
  }
}

TEST(ConfigRegistryTest, FormatsTomlValues) {
  EXPECT_EQ(FormatTomlValue(Value(std::string("a\"b\\c"))), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(FormatTomlValue(Value(std::vector<int>{64, 64})), "[64, 64]");
  EXPECT_EQ(FormatTomlValue(Value(true)), "true");
  EXPECT_EQ(FormatTomlValue(Value(std::in_place_type<int>, 7)), "7");
}

TEST(ConfigRegistryTest, SuggestsObviousKeysOnly) {
  EXPECT_EQ(SuggestKey("channel.bandwith_hz"), " (did you mean 'channel.bandwidth_hz'?)");
  EXPECT_EQ(SuggestKey("flight.bandwidth_hz"), " (did you mean 'channel.bandwidth_hz'?)");
  EXPECT_EQ(SuggestKey("steps"), " (did you mean 'flight.steps'?)");
  EXPECT_EQ(SuggestKey("channel.zzzzzzzz"), "");
  EXPECT_EQ(SuggestSection("chanel"), " (did you mean 'channel'?)");
  EXPECT_EQ(SuggestSection("weather"), "");
}

}  // namespace
}  // namespace fwuav::config_internal
