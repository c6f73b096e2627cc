// End-to-end tests of `fwuav train` and `fwuav evaluate` on the real binary: determinism,
// resuming after SIGKILL, and clear errors for bad checkpoints.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/test_util.h"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace fwuav::testing;

namespace {

// A small but real training problem: 3 UAVs, 20-step episodes, learning from episode 2 on.
const std::vector<std::string> kTiny = {"--uavs",  "3",
                                        "--steps", "20",
                                        "--seed",  "5",
                                        "--set",   "ddqn.batch_size=32",
                                        "--set",   "ddqn.warmup_transitions=32",
                                        "--set",   "ddqn.replay_capacity=200",
                                        "--set",   "ddqn.target_period=10",
                                        "--set",   "ddqn.epsilon_decay=0.99"};

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& a : v) s += " " + a;
  return s;
}

class TrainE2eTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTestDir("fwuav_train",
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& args, std::string* err = nullptr) {
    const RunResult r = RunFwuav(args, dir_);
    if (err) *err = r.err;
    return r.status;
  }

  std::string Train(const std::string& out, int episodes, const std::string& extra = "") {
    return "train" + Join(kTiny) + " --episodes " + std::to_string(episodes) + " --out " +
           (dir_ / out).string() + " " + extra;
  }

  fs::path dir_;
};

TEST_F(TrainE2eTest, SameSeedAndThreadsGiveIdenticalTrainingCsv) {
  ASSERT_EQ(Run(Train("a", 6, "--threads 2")), 0);
  ASSERT_EQ(Run(Train("b", 6, "--threads 2")), 0);
  const std::string a = Slurp(dir_ / "a" / "training.csv");
  EXPECT_EQ(a, Slurp(dir_ / "b" / "training.csv"));
  EXPECT_EQ(Slurp(dir_ / "a" / "checkpoint.safetensors"),
            Slurp(dir_ / "b" / "checkpoint.safetensors"));
  // 6 episodes x 5 strategies + header.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 31);
  EXPECT_THAT(a, HasSubstr("episode,epsilon,strategy,ee_bits_per_j"));
  EXPECT_THAT(a, HasSubstr(",ddqn,"));
  // Thread count does not change the numbers either.
  ASSERT_EQ(Run(Train("c", 6, "--threads 1")), 0);
  EXPECT_EQ(a, Slurp(dir_ / "c" / "training.csv"));
}

TEST_F(TrainE2eTest, SigkillThenResumeReachesTheSameFinalCheckpoint) {
  const int episodes = 30;
  ASSERT_EQ(Run(Train("whole", episodes, "--checkpoint-every 2")), 0);

  // Start the same run, kill it with SIGKILL once a few checkpoints exist, resume; twice.
  const fs::path out = dir_ / "killed";
  for (int kill_round = 0; kill_round < 2; ++kill_round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::string cmd = std::string(FWUAV_BINARY) + " " +
                        Train("killed", episodes, "--checkpoint-every 2") +
                        (kill_round > 0 ? " --resume" : "") + " >/dev/null 2>&1";
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // Wait until training.csv has rows past the next checkpoint, then kill mid-run.
    const std::size_t want_lines = 1 + 5 * (3 + 5 * kill_round);
    for (int i = 0; i < 6000; ++i) {
      const std::string csv = Slurp(out / "training.csv");
      if (static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) >= want_lines) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "round " << kill_round << ": finished before the kill";
  }
  ASSERT_EQ(Run(Train("killed", episodes, "--checkpoint-every 2 --resume")), 0);
  EXPECT_EQ(Slurp(out / "training.csv"), Slurp(dir_ / "whole" / "training.csv"));
  EXPECT_EQ(Slurp(out / "checkpoint.safetensors"),
            Slurp(dir_ / "whole" / "checkpoint.safetensors"));
}

TEST_F(TrainE2eTest, SecondRunIntoTheSameFolderRefusesWithoutResume) {
  ASSERT_EQ(Run(Train("a", 2)), 0);
  std::string err;
  EXPECT_EQ(Run(Train("a", 2), &err), 2);
  EXPECT_THAT(err, HasSubstr("--resume"));
}

TEST_F(TrainE2eTest, EvaluateAndSimulateWithACheckpoint) {
  ASSERT_EQ(Run(Train("t", 3)), 0);
  const std::string ckpt = (dir_ / "t").string();
  ASSERT_EQ(Run("evaluate --checkpoint " + ckpt + " --episodes 3 --seed 9 --out " +
                (dir_ / "e").string()),
            0);
  const std::string eps = Slurp(dir_ / "e" / "episodes.csv");
  EXPECT_EQ(std::count(eps.begin(), eps.end(), '\n'), 1 + 3 * 5);
  EXPECT_THAT(eps, HasSubstr(",ddqn,3,"));
  // Greedy evaluation is deterministic.
  ASSERT_EQ(Run("evaluate --checkpoint " + ckpt + " --episodes 3 --seed 9 --out " +
                (dir_ / "e2").string()),
            0);
  EXPECT_EQ(eps, Slurp(dir_ / "e2" / "episodes.csv"));
  ASSERT_EQ(Run("simulate --strategy ddqn --checkpoint " + ckpt +
                "/checkpoint.safetensors --episodes 2 --out " + (dir_ / "s").string()),
            0);
  EXPECT_THAT(Slurp(dir_ / "s" / "episodes.csv"), HasSubstr(",ddqn,3,"));
}

// Training and evaluation run unchanged with moving users (issue: mobile users): the same
// command plus --set mobility.*, deterministic, and the users' motion reaches the results (the
// min-radius orbit, whose EE depends only on the users, differs from the static run's).
TEST_F(TrainE2eTest, TrainAndEvaluateUnderMobility) {
  const std::string moving =
      "--set mobility.model=random-waypoint --set mobility.speed_min_mps=10 "
      "--set mobility.speed_max_mps=20";
  ASSERT_EQ(Run(Train("static", 4)), 0);
  ASSERT_EQ(Run(Train("moving", 4, moving)), 0);
  ASSERT_EQ(Run(Train("moving2", 4, moving)), 0);
  const std::string csv = Slurp(dir_ / "moving" / "training.csv");
  EXPECT_EQ(csv, Slurp(dir_ / "moving2" / "training.csv"));
  const auto rows = ReadCsv(dir_ / "moving" / "training.csv");
  ASSERT_EQ(rows.size(), 1u + 4 * 5);  // header, 4 episodes x 5 strategies
  const auto static_rows = ReadCsv(dir_ / "static" / "training.csv");
  ASSERT_EQ(static_rows.size(), rows.size());
  int differing_min_radius = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 9u) << "row " << i;
    const double ee = std::stod(rows[i][3]);
    EXPECT_TRUE(std::isfinite(ee) && ee > 0) << "row " << i << ": ee " << rows[i][3];
    if (rows[i][2] == "min-radius") {
      EXPECT_EQ(rows[i][6], "1") << "row " << i;  // normalised to itself
      if (rows[i][3] != static_rows[i][3]) ++differing_min_radius;
    }
  }
  EXPECT_EQ(differing_min_radius, 4);
  // The checkpoint evaluates under mobility too, greedily and deterministically.
  const std::string ev = "evaluate --checkpoint " + (dir_ / "moving").string() +
                         " --episodes 2 --seed 3 " + moving + " --out ";
  ASSERT_EQ(Run(ev + (dir_ / "e1").string()), 0);
  ASSERT_EQ(Run(ev + (dir_ / "e2").string()), 0);
  const std::string eps = Slurp(dir_ / "e1" / "episodes.csv");
  EXPECT_THAT(eps, HasSubstr(",ddqn,3,"));
  EXPECT_EQ(eps, Slurp(dir_ / "e2" / "episodes.csv"));
}

TEST_F(TrainE2eTest, BadCheckpointsExitTwoWithAClearMessage) {
  ASSERT_EQ(Run(Train("t", 1)), 0);
  const fs::path ckpt = dir_ / "t" / "checkpoint.safetensors";
  std::string err;
  // Another fleet size.
  EXPECT_EQ(
      Run("evaluate --checkpoint " + ckpt.string() + " --uavs 4 --out " + (dir_ / "x").string(),
          &err),
      2);
  EXPECT_THAT(err, HasSubstr("--uavs = 4"));
  // Truncated file.
  const std::string bytes = Slurp(ckpt);
  std::ofstream(dir_ / "trunc.safetensors", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(Run("evaluate --checkpoint " + (dir_ / "trunc.safetensors").string() + " --out " +
                    (dir_ / "x").string(),
                &err),
            2);
  EXPECT_THAT(err, HasSubstr("trunc.safetensors"));
  // Not a checkpoint at all.
  std::ofstream(dir_ / "junk.safetensors") << "hello, world";
  EXPECT_EQ(Run("evaluate --checkpoint " + (dir_ / "junk.safetensors").string() + " --out " +
                    (dir_ / "x").string(),
                &err),
            2);
  EXPECT_THAT(err, HasSubstr("junk.safetensors"));
  // Wrong format version.
  std::string other = bytes;
  const auto at = other.find("\"format_version\":\"1\"");
  ASSERT_NE(at, std::string::npos);
  other[at + 18] = '7';
  std::ofstream(dir_ / "v7.safetensors", std::ios::binary) << other;
  EXPECT_EQ(Run("evaluate --checkpoint " + (dir_ / "v7.safetensors").string() + " --out " +
                    (dir_ / "x").string(),
                &err),
            2);
  EXPECT_THAT(err, HasSubstr("format_version 7"));
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

}  // namespace

namespace {

TEST_F(TrainE2eTest, ConcurrentRunIntoTheSameFolderRefuses) {
  // Hold the folder's lock from a long run, then start a second one.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd =
        "exec " + std::string(FWUAV_BINARY) + " " + Train("busy", 1000) + " >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 200 && !fs::exists(dir_ / "busy" / "training.csv"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string before = Slurp(dir_ / "busy" / "config.json");
  std::string err;
  EXPECT_EQ(Run(Train("busy", 1000, "--resume"), &err), 2);
  EXPECT_THAT(err, HasSubstr("another fwuav run is using this folder"));
  EXPECT_EQ(Run(Train("busy", 1000), &err), 2);
  EXPECT_EQ(Slurp(dir_ / "busy" / "config.json"), before);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace

namespace {

// A disk that fills up mid-run: a 3 MiB tmpfs holds one checkpoint (1.9 MB) but not a second
// one beside it (written to a temporary file before the rename). The run must fail with exit
// status 1 and a clear message, leaving the previous checkpoint intact and loadable.
TEST_F(TrainE2eTest, FullDiskFailsCleanlyAndKeepsThePreviousCheckpoint) {
  const fs::path mnt = dir_ / "tiny";
  fs::create_directories(mnt);
  const std::string mount = "mount -t tmpfs -o size=3m tmpfs " + mnt.string() + " 2>/dev/null";
  if (std::system(mount.c_str()) != 0) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  std::string err;
  const int status = Run(
      "train" + Join(kTiny) + " --episodes 6 --checkpoint-every 2 --out " + (mnt / "run").string(),
      &err);
  const std::string ckpt = (mnt / "run" / "checkpoint.safetensors").string();
  EXPECT_EQ(status, 1) << err;
  EXPECT_THAT(err, HasSubstr("No space left on device"));
  // One error line, after the progress lines.
  EXPECT_THAT(err.substr(err.rfind("\ntrain:") + 1), HasSubstr("\nfwuav: error: checkpoint "))
      << err;
  EXPECT_FALSE(fs::exists(ckpt + ".tmp"));
  // The first checkpoint (2 episodes) is intact: evaluate can use it.
  const int eval =
      Run("evaluate --checkpoint " + ckpt + " --episodes 1 --out " + (dir_ / "e").string(), &err);
  EXPECT_EQ(eval, 0) << err;
  std::system(("umount " + mnt.string()).c_str());
}

}  // namespace
