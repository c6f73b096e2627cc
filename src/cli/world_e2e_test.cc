// End-to-end tests of named worlds (--world, sweep.world) and Thomas users on the real binary:
// what the run records, that the world reaches the trials, and bad input (exit 2, one line, no
// output).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/test_util.h"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace fwuav::testing;

namespace {

class WorldE2eTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("fwuav_world_e2e",
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Run(const std::string& args) { return RunFwuav(args, dir_); }
  std::string Out(const std::string& name) { return (dir_ / name).string(); }
  nlohmann::json Json(const fs::path& p) { return nlohmann::json::parse(Slurp(p)); }
  // The users column of a run's episodes.csv.
  std::vector<std::string> Users(const std::string& name) {
    std::vector<std::string> users;
    const auto rows = ReadCsv(dir_ / name / "episodes.csv");
    for (std::size_t i = 1; i < rows.size(); ++i) users.push_back(rows[i][3]);
    return users;
  }
  // A bad-input run: exit 2, one line on stderr holding every part, no output folder.
  void ExpectBadInput(const RunResult& r, const std::vector<std::string>& parts,
                      const std::string& out) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& p : parts) EXPECT_THAT(r.err, HasSubstr(p));
    EXPECT_FALSE(fs::exists(out));
  }

  fs::path dir_;
};

constexpr const char* kSim = "simulate --strategy min-radius --uavs 4 --episodes 4 --steps 3 ";

TEST_F(WorldE2eTest, HotspotsOverAPresetMovesTheUsersAndIsRecorded) {
  const RunResult h = Run(std::string(kSim) + "--preset quick --world hotspots --out " + Out("h"));
  ASSERT_EQ(h.status, 0) << h.err;
  const nlohmann::json j = Json(dir_ / "h" / "config.json");
  EXPECT_EQ(j["run"]["world"], "hotspots");
  EXPECT_EQ(j["trial"]["users"], "thomas");
  EXPECT_EQ(j["trial"]["cluster_density_per_km2"], 0.5);
  EXPECT_EQ(j["trial"]["cluster_sigma_m"], 100.0);
  EXPECT_EQ(j["ddqn"]["batch_size"], 64);  // quick's: the preset and the world combine
  const RunResult p = Run(std::string(kSim) + "--preset quick --out " + Out("p"));
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(Json(dir_ / "p" / "config.json")["trial"]["users"], "ppp");
  EXPECT_EQ(Json(dir_ / "p" / "config.json")["run"]["world"], "");
  // Same seed, other users: the world reached the trials.
  ASSERT_EQ(Users("h").size(), 4u);
  EXPECT_NE(Users("h"), Users("p"));
}

TEST_F(WorldE2eTest, ThePaperWorldIsTheDefaultRunByteForByte) {
  ASSERT_EQ(Run(std::string(kSim) + "--world paper --out " + Out("w")).status, 0);
  ASSERT_EQ(Run(std::string(kSim) + "--out " + Out("d")).status, 0);
  EXPECT_EQ(Slurp(dir_ / "w" / "episodes.csv"), Slurp(dir_ / "d" / "episodes.csv"));
  nlohmann::json w = Json(dir_ / "w" / "config.json"), d = Json(dir_ / "d" / "config.json");
  EXPECT_EQ(w["run"]["world"], "paper");
  w.erase("run");
  d.erase("run");
  EXPECT_EQ(w, d);
}

// The ee_bits_per_j column of a run's episodes.csv.
std::vector<double> Ee(const fs::path& run) {
  std::vector<double> ee;
  const auto rows = ReadCsv(run / "episodes.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) ee.push_back(std::stod(rows[i][6]));
  return ee;
}

TEST_F(WorldE2eTest, UrbanChangesTheChannelOnTheSameTrials) {
  ASSERT_EQ(Run(std::string(kSim) + "--world urban --out " + Out("u")).status, 0);
  ASSERT_EQ(Run(std::string(kSim) + "--world urban-power --out " + Out("w")).status, 0);
  ASSERT_EQ(Run(std::string(kSim) + "--out " + Out("p")).status, 0);
  const nlohmann::json u = Json(dir_ / "u" / "config.json");
  EXPECT_EQ(u["run"]["world"], "urban");
  EXPECT_EQ(u["channel"]["model"], "al-hourani");
  EXPECT_EQ(u["channel"]["environment"], "urban");
  EXPECT_EQ(u["channel"]["los"], "db-mean");
  EXPECT_EQ(u["channel"]["antenna"], "cone");
  EXPECT_EQ(u["channel"]["carrier_ghz"], 2.0);
  EXPECT_EQ(Json(dir_ / "w" / "config.json")["channel"]["los"], "power-mean");
  const nlohmann::json p = Json(dir_ / "p" / "config.json");
  EXPECT_EQ(p["channel"]["model"], "paper");
  // The same trials (the channel draws nothing), another energy efficiency on each.
  EXPECT_EQ(Users("u"), Users("p"));
  const std::vector<double> ee_u = Ee(dir_ / "u"), ee_w = Ee(dir_ / "w"), ee_p = Ee(dir_ / "p");
  ASSERT_EQ(ee_u.size(), 4u);
  ASSERT_EQ(ee_p.size(), 4u);
  ASSERT_EQ(ee_w.size(), 4u);
  for (std::size_t i = 0; i < ee_u.size(); ++i) {
    // Urban losses (eta, NLoS) are above the paper's LoS-only law: less EE at the same orbits.
    EXPECT_LT(ee_u[i], ee_p[i]) << i;
    EXPECT_NE(ee_w[i], ee_u[i]) << i;
  }
}

TEST_F(WorldE2eTest, ChannelKeysThatDoNotApplyAreBadInput) {
  ExpectBadInput(
      Run(std::string(kSim) + "--world urban --set channel.decorrelation_m=20 --out " + Out("a")),
      {"channel.decorrelation_m = 20.0 applies only to channel.los = 'sampled', not "
       "channel.los = 'db-mean'"},
      Out("a"));
  ExpectBadInput(
      Run(std::string(kSim) + "--world urban --set channel.pathloss_exponent=3 --out " + Out("b")),
      {"channel.pathloss_exponent = 3.0 applies only to channel.model = 'paper', not "
       "channel.model = 'al-hourani'"},
      Out("b"));
  ExpectBadInput(Run(std::string(kSim) + "--set channel.carrier_ghz=3.5 --out " + Out("c")),
                 {"channel.carrier_ghz = 3.5 applies only to channel.model = 'al-hourani', "
                  "'3gpp-uma-av' or '3gpp-umi-av', not channel.model = 'paper'"},
                 Out("c"));
  ExpectBadInput(Run(std::string(kSim) +
                     "--world dense-urban --set channel.model=3gpp-uma-av "
                     "--out " +
                     Out("d")),
                 {"channel.environment = 'dense-urban' applies only to channel.model = "
                  "'al-hourani', not channel.model = '3gpp-uma-av'"},
                 Out("d"));
  ExpectBadInput(Run(std::string(kSim) + "--set channel.model=al-hourni --out " + Out("e")),
                 {"channel.model = 'al-hourni': must be one of paper, al-hourani, 3gpp-uma-av, "
                  "3gpp-umi-av (did you mean 'al-hourani'?)"},
                 Out("e"));
}

TEST_F(WorldE2eTest, ConfigPrintsTheWorldsChannel) {
  const RunResult r = Run("config --world urban-power");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\nmodel = \"al-hourani\"\n"));
  EXPECT_THAT(r.out, HasSubstr("\nenvironment = \"urban\"\n"));
  EXPECT_THAT(r.out, HasSubstr("\nlos = \"power-mean\"\n"));
  const RunResult paper = Run("config --world paper");
  ASSERT_EQ(paper.status, 0) << paper.err;
  EXPECT_EQ(paper.out, Run("config").out);
  const RunResult bad = Run("config --world urban --set channel.near_field_loss_db=-30");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("channel.near_field_loss_db = -30.0 applies only to "
                                 "channel.model = 'paper', not channel.model = 'al-hourani'"));
}

TEST_F(WorldE2eTest, SetGoesOverTheWorld) {
  ASSERT_EQ(
      Run(std::string(kSim) + "--world hotspots --set trial.cluster_sigma_m=50 --out " + Out("s"))
          .status,
      0);
  const nlohmann::json j = Json(dir_ / "s" / "config.json");
  EXPECT_EQ(j["trial"]["users"], "thomas");
  EXPECT_EQ(j["trial"]["cluster_sigma_m"], 50.0);
}

TEST_F(WorldE2eTest, BadWorldsAndHotspotKeysAreBadInput) {
  ExpectBadInput(Run(std::string(kSim) + "--world mars --out " + Out("a")),
                 {"--world = 'mars': unknown world; expected one of dense-urban, hotspots, paper, "
                  "uma-av-sampled, urban, urban-hotspots, urban-power"},
                 Out("a"));
  std::ofstream(dir_ / "bad.toml") << "[trial]\nusers = \"thomas\"\n[flight]\nsteps = 9\n";
  ExpectBadInput(Run(std::string(kSim) + "--world " + Out("bad.toml") + " --out " + Out("b")),
                 {Out("bad.toml") + ":3:2: [flight]: a world may set only [channel] and [trial]"},
                 Out("b"));
  ExpectBadInput(Run(std::string(kSim) + "--set trial.cluster_sigma_m=50 --out " + Out("c")),
                 {"trial.cluster_sigma_m = 50.0 applies only to trial.users = 'thomas', not "
                  "trial.users = 'ppp'"},
                 Out("c"));
  ExpectBadInput(Run(std::string(kSim) +
                     "--world hotspots --set trial.cluster_density_per_km2=0 --out " + Out("d")),
                 {"trial.cluster_density_per_km2 = 0.0: must be in (0, 10000]"}, Out("d"));
  ExpectBadInput(Run("sweep --world mars --uavs 2 --out " + Out("e")),
                 {"--world = 'mars': unknown world; expected one of dense-urban, hotspots, paper, "
                  "uma-av-sampled, urban, urban-hotspots, urban-power"},
                 Out("e"));
}

constexpr const char* kSmallLearner =
    "--set ddqn.batch_size=4 --set ddqn.warmup_transitions=4 --set ddqn.replay_capacity=20 ";

TEST_F(WorldE2eTest, EvaluateTakesTheWorldOverTheCheckpointsConfiguration) {
  ASSERT_EQ(Run("train --uavs 2 --episodes 1 --steps 3 " + std::string(kSmallLearner) + "--out " +
                Out("t"))
                .status,
            0);
  const RunResult e = Run("evaluate --checkpoint " + Out("t") +
                          " --episodes 2 --steps 3 --world hotspots --out " + Out("e"));
  ASSERT_EQ(e.status, 0) << e.err;
  const nlohmann::json j = Json(dir_ / "e" / "config.json");
  EXPECT_EQ(j["run"]["world"], "hotspots");
  EXPECT_EQ(j["trial"]["users"], "thomas");
  EXPECT_EQ(j["ddqn"]["batch_size"], 4);  // the checkpoint's learner
}

TEST_F(WorldE2eTest, SweepRecordsItsWorldInEveryConfig) {
  const RunResult r =
      Run("sweep --uavs 2 --train-episodes 1 --eval-episodes 2 --steps 3 --learners ddqn "
          "--log-steps-uavs 0 --world hotspots " +
          std::string(kSmallLearner) + "--out " + Out("s"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json top = Json(dir_ / "s" / "config.json");
  EXPECT_EQ(top["sweep"]["world"], "hotspots");
  EXPECT_EQ(top["trial"]["users"], "thomas");
  const nlohmann::json job = Json(dir_ / "s" / "u02" / "config.json");
  EXPECT_EQ(job["run"]["world"], "hotspots");
  EXPECT_EQ(job["trial"]["users"], "thomas");
  // Another world in the same folder is another sweep.
  const RunResult again =
      Run("sweep --uavs 2 --train-episodes 1 --eval-episodes 2 --steps 3 --learners ddqn "
          "--log-steps-uavs 0 " +
          std::string(kSmallLearner) + "--out " + Out("s"));
  EXPECT_EQ(again.status, 2) << again.err;
  EXPECT_THAT(again.err, HasSubstr("holds a different sweep"));
}

}  // namespace

// channel.los = sampled: the draws are keyed on geometry and the trial's channel seed, so the
// numbers do not depend on the thread count (the oracle scores on the same realisation).
TEST_F(WorldE2eTest, SampledWorldIsTheSameOnOneAndTwoThreads) {
  const std::string sim =
      "simulate --strategy all --oracle-trials 1 --uavs 3 --episodes 2 "
      "--steps 5 --world uma-av-sampled --seed 4 ";
  ASSERT_EQ(Run(sim + "--threads 1 --out " + Out("one")).status, 0);
  ASSERT_EQ(Run(sim + "--threads 2 --out " + Out("two")).status, 0);
  ASSERT_EQ(Run("simulate --strategy all --oracle-trials 1 --uavs 3 --episodes 2 "
                "--steps 5 --world urban --seed 4 --threads 1 --out " +
                Out("db"))
                .status,
            0);
  const std::string one = Slurp(dir_ / "one" / "episodes.csv");
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, Slurp(dir_ / "two" / "episodes.csv"));
  EXPECT_NE(one, Slurp(dir_ / "db" / "episodes.csv"));
}
