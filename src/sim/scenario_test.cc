#include "sim/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "util/rng.h"

namespace fwuav {
namespace {

using ::testing::HasSubstr;

Trial Parse(const std::string& text) {
  return ParseScenario(text, "s.json", FlightParams{}, TrialParams{});
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioTest, ParsesUsersCentersAndDefaults) {
  const Trial t = Parse(R"({"area_m": 2000, "users": [[0, 0], [1050, 0]],
      "uavs": [{"center": [0, 0]}, {"center": [1000, 0], "phase_rad": 1.5, "radius_m": 200,
                "height_m": 40}]})");
  EXPECT_EQ(t.area_m, 2000.0);
  EXPECT_EQ(t.users(), 2);
  EXPECT_EQ(t.uavs(), 2);
  EXPECT_EQ(t.phase_rad[0], 0.0);
  EXPECT_EQ(t.radius_m[0], 50.0);   // r_min
  EXPECT_EQ(t.height_m[0], 100.0);  // initial height
  EXPECT_EQ(t.phase_rad[1], 1.5);
  EXPECT_EQ(t.radius_m[1], 200.0);
  EXPECT_EQ(t.height_m[1], 40.0);
  EXPECT_EQ(t.neighbours[0], std::vector<int>{1});
}

TEST(ScenarioTest, RejectsBadInputWithThePathAndValue) {
  EXPECT_THAT(ErrorOf("{\"area_m\": 10,"), HasSubstr("malformed JSON"));
  EXPECT_THAT(ErrorOf(R"({"area_m": 10, "users": [], "uavs": [{"center": [1, 1]}]})"),
              HasSubstr("users: no users"));
  EXPECT_THAT(ErrorOf(R"({"area_m": 10, "users": [[1, 1]], "uavs": []})"),
              HasSubstr("uavs: no UAVs"));
  EXPECT_THAT(ErrorOf(R"({"area_m": 10, "users": [[1, 11]], "uavs": [{"center": [1, 1]}]})"),
              HasSubstr("users[0][1]: = 11 outside [0, 10]"));
  EXPECT_THAT(ErrorOf(R"({"area_m": 10, "users": [[1, 1]], "uavs": [{"center": [1, "a"]}]})"),
              HasSubstr("uavs[0].center[1]: expected a number, got \"a\""));
  EXPECT_THAT(
      ErrorOf(R"({"area_m": 10, "users": [[1, 1]], "uavs": [{"center": [1, 1], "radius_m": 20}]})"),
      HasSubstr("uavs[0].radius_m: = 20 outside [50, 1000]"));
  EXPECT_THAT(
      ErrorOf(R"({"area_m": 10, "users": [[1, 1]], "uavs": [{"center": [1, 1], "height": 20}]})"),
      HasSubstr("unknown key 'height'"));
  EXPECT_THAT(ErrorOf(R"({"users": [[1, 1]], "uavs": [{"center": [1, 1]}]})"),
              HasSubstr("area_m: missing"));
  EXPECT_THAT(ErrorOf(R"({"area_m": -3, "users": [[1, 1]], "uavs": [{"center": [1, 1]}]})"),
              HasSubstr("area_m"));
  EXPECT_THAT(ErrorOf(R"([1, 2])"), HasSubstr("expected a JSON object"));
}

// channel_seed (the key of channel.los = sampled, model.md §11): optional, any uint64.
TEST(ScenarioTest, ChannelSeedIsOptionalAndAnyUint64) {
  const std::string rest = R"("area_m": 10, "users": [[1, 1]], "uavs": [{"center": [1, 1]}])";
  EXPECT_EQ(Parse("{" + rest + "}").channel_seed, DeriveSeed(0, RngStream::kChannel, 0));
  EXPECT_EQ(Parse(R"({"channel_seed": 0, )" + rest + "}").channel_seed, 0u);
  EXPECT_EQ(Parse(R"({"channel_seed": 18446744073709551615, )" + rest + "}").channel_seed,
            ~std::uint64_t{0});
  EXPECT_THAT(ErrorOf(R"({"channel_seed": -1, )" + rest + "}"),
              HasSubstr("channel_seed: expected an integer in [0, 2^64), got -1"));
  EXPECT_THAT(ErrorOf(R"({"channel_seed": 1.5, )" + rest + "}"), HasSubstr("channel_seed"));
  EXPECT_THAT(ErrorOf(R"({"channel_seed": "7", )" + rest + "}"), HasSubstr("channel_seed"));
}

TEST(ScenarioTest, UnreadableFileIsAScenarioError) {
  EXPECT_THROW(LoadScenario("/nonexistent/s.json", FlightParams{}, TrialParams{}), ScenarioError);
}

}  // namespace
}  // namespace fwuav

namespace fwuav {
namespace {

TEST(ScenarioTest, FuzzFindingsHugeNumbersAndControlCharactersInKeys) {
  // Found by fuzz/scenario_fuzzer: a number beyond double range escaped as json::out_of_range,
  // and an unknown key holding a newline broke the one-line message.
  EXPECT_THAT(ErrorOf(R"({"area_m": 1e400, "users": [[1, 1]], "uavs": [{"center": [1, 1]}]})"),
              HasSubstr("malformed JSON"));
  const std::string msg = ErrorOf(
      "{\"area_m\": 10, \"a\\nb\": 1, \"users\": [[1, 1]], \"uavs\": [{\"center\": [1, 1]}]}");
  EXPECT_THAT(msg, HasSubstr("unknown key 'a\\nb'"));
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace fwuav
