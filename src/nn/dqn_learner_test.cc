#include "nn/dqn_learner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "nn/gemm.h"

// Counts malloc calls of this process while `g_count_mallocs` is set (operator new, Eigen and
// std::vector all end in malloc), forwarding to glibc's implementation. Not under AddressSanitizer,
// which owns malloc itself.
namespace {
std::atomic<bool> g_count_mallocs{false};
std::atomic<long> g_mallocs{0};
}  // namespace
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCountingMallocs = false;
#else
constexpr bool kCountingMallocs = true;
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_count_mallocs.load(std::memory_order_relaxed)) {
    g_mallocs.fetch_add(1);
    if (std::getenv("FWUAV_TRAP_MALLOC") != nullptr) __builtin_trap();  // for a debugger
  }
  return __libc_malloc(size);
}
#endif

namespace fwuav {
namespace {

LearnerConfig SmallConfig() {
  LearnerConfig c;
  c.batch_size = 32;
  c.replay_capacity = 200;
  c.warmup_transitions = 50;
  c.target_period = 1000;
  return c;
}

std::vector<float> RandomState(std::mt19937_64& rng, int n = 64) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> s(n);
  for (float& x : s) x = u(rng);
  return s;
}

void FillBuffer(DqnLearner& learner, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < n; ++i) {
    const auto s = RandomState(rng);
    const auto s2 = RandomState(rng);
    learner.Store(s, static_cast<int>(rng() % 5), static_cast<float>(s[0]), s2);
  }
}

bool SameParameters(const DuelingNetwork& a, const DuelingNetwork& b) {
  return std::equal(a.parameters().begin(), a.parameters().end(), b.parameters().begin());
}

TEST(DqnLearner, NoLearningBeforeWarmup) {
  DqnLearner learner(SmallConfig(), 1);
  FillBuffer(learner, 49, 2);
  const std::vector<float> before(learner.online().parameters().begin(),
                                  learner.online().parameters().end());
  EXPECT_FALSE(learner.Learn().has_value());
  EXPECT_EQ(learner.gradient_steps(), 0);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), learner.online().parameters().begin()));
  FillBuffer(learner, 1, 3);
  EXPECT_TRUE(learner.Learn().has_value());
  EXPECT_EQ(learner.gradient_steps(), 1);
}

TEST(DqnLearner, TargetIsADeepCopyUpdatedExactlyEveryTargetPeriod) {
  LearnerConfig c = SmallConfig();
  c.target_period = 3;
  c.adam.learning_rate = 1e-3;
  DqnLearner learner(c, 7);
  ASSERT_TRUE(SameParameters(learner.online(), learner.target()));
  ASSERT_NE(learner.online().parameters().data(), learner.target().parameters().data());
  FillBuffer(learner, 100, 8);
  const std::vector<float> initial(learner.target().parameters().begin(),
                                   learner.target().parameters().end());
  for (int step = 1; step <= 7; ++step) {
    ASSERT_TRUE(learner.Learn().has_value());
    const bool synced = step % 3 == 0;
    EXPECT_EQ(learner.target_syncs(), step / 3) << step;
    EXPECT_EQ(SameParameters(learner.online(), learner.target()), synced) << step;
    if (step < 3) {
      EXPECT_TRUE(
          std::equal(initial.begin(), initial.end(), learner.target().parameters().begin()));
    }
  }
  learner.SyncTarget();
  EXPECT_TRUE(SameParameters(learner.online(), learner.target()));
  EXPECT_EQ(learner.target_syncs(), 3);
}

// Batch of one transition (buffer of one): the loss equals the hand-built double-DQN target.
TEST(DqnLearner, LossUsesTheDoubleDqnTargetOnTheTakenAction) {
  for (LossKind kind : {LossKind::kMse, LossKind::kHuber}) {
    LearnerConfig c;
    c.batch_size = 1;
    c.replay_capacity = 1;
    c.warmup_transitions = 1;
    c.discount = 0.5;
    c.loss = kind;
    c.huber_delta = 0.05;
    c.adam.learning_rate = 1e-2;
    DqnLearner learner(c, 5);
    std::mt19937_64 rng(6);
    const auto s = RandomState(rng);
    const auto s2 = RandomState(rng);
    learner.Store(s, 3, 0.7f, s2);
    // A few steps so that online and target differ.
    for (int i = 0; i < 3; ++i) learner.Learn();
    ASSERT_FALSE(SameParameters(learner.online(), learner.target()));
    float q_s[5], q_s2_online[5];
    learner.QValues(s.data(), q_s);
    learner.QValues(s2.data(), q_s2_online);
    DuelingNetwork target = learner.target();
    const float* q_s2_target = target.Forward(s2.data(), 1);
    const int best = static_cast<int>(std::max_element(q_s2_online, q_s2_online + 5) - q_s2_online);
    const double y = 0.7 + 0.5 * q_s2_target[best];
    const double d = q_s[3] - y;
    const double want = kind == LossKind::kMse ? d * d
                        : std::abs(d) <= 0.05  ? 0.5 * d * d
                                               : 0.05 * (std::abs(d) - 0.025);
    const std::optional<float> loss = learner.Learn();
    ASSERT_TRUE(loss.has_value());
    EXPECT_NEAR(*loss, want, 1e-5 * (1 + want)) << (kind == LossKind::kMse ? "mse" : "huber");
  }
}

// Learn() runs the batch in blocks of samples (192 in dqn_learner.h); with a batch of 450
// (blocks 192 + 192 + 66) its loss and gradients must equal those of the plain algorithm over the
// whole batch at once, rebuilt here from the same sampled indices: one online pass on s', the
// target pass on s', the online pass on s, dL/dQ on the taken actions, one Backward. With the
// AVX-512 kernels block accumulation is exact, so the gradients are compared bit for bit.
TEST(DqnLearner, BlockedStepEqualsOnePassOverTheBatch) {
  LearnerConfig c;
  c.batch_size = 450;
  c.replay_capacity = 600;
  c.warmup_transitions = 600;
  c.discount = 0.3;
  DqnLearner learner(c, 21);
  FillBuffer(learner, 600, 22);
  learner.Learn();  // online and target now differ
  learner.SyncTarget();
  learner.Learn();
  ASSERT_FALSE(SameParameters(learner.online(), learner.target()));

  // The reference, from copies taken before the step.
  std::mt19937_64 rng = learner.rng();
  DuelingNetwork online = learner.online();
  DuelingNetwork target = learner.target();
  const int b = c.batch_size;
  std::vector<int> idx(b);
  learner.replay().SampleIndices(rng, idx);
  std::vector<float> s(64 * b), s2(64 * b), r(b);
  std::vector<int> a(b);
  learner.replay().Gather(idx, s.data(), s2.data(), a.data(), r.data());
  std::vector<int> best(b);
  const float* qn = online.Forward(s2.data(), b);
  for (int j = 0; j < b; ++j)
    best[j] = static_cast<int>(std::max_element(qn + 5 * j, qn + 5 * j + 5) - (qn + 5 * j));
  std::vector<float> y(b);
  const float* qt = target.Forward(s2.data(), b);
  for (int j = 0; j < b; ++j) y[j] = r[j] + 0.3f * qt[5 * j + best[j]];
  const float* q = online.Forward(s.data(), b);
  std::vector<float> dq(5 * b, 0.0f);
  double want_loss = 0;
  for (int j = 0; j < b; ++j) {
    const float d = q[5 * j + a[j]] - y[j];
    want_loss += static_cast<double>(d) * d;
    dq[5 * j + a[j]] = 2.0f * d * (1.0f / static_cast<float>(b));  // as Learn() rounds it
  }
  want_loss /= b;
  online.Backward(dq.data(), b);

  const std::optional<float> loss = learner.Learn();
  ASSERT_TRUE(loss.has_value());
  EXPECT_NEAR(*loss, want_loss, 1e-6 * (1 + want_loss));
  const auto got = learner.online().gradients();
  const auto want = online.gradients();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (NativeKernelsEnabled()) {
      ASSERT_EQ(got[i], want[i]) << "gradient " << i;
    } else {
      ASSERT_NEAR(got[i], want[i], 1e-6 + 1e-4 * std::abs(want[i])) << "gradient " << i;
    }
  }
}

// A contextual bandit (γ = 0): the reward of action a is state feature a, so Q(s, a) = s[a]
// and the best action is the index of the largest of the first five features. Learning must cut
// the loss and find the best action far more often than chance (1 in 5).
TEST(DqnLearner, LearnsATinyBandit) {
  LearnerConfig c;
  c.batch_size = 64;
  c.replay_capacity = 2000;
  c.warmup_transitions = 64;
  c.discount = 0.0;
  c.adam.learning_rate = 1e-3;
  DqnLearner learner(c, 11);
  std::mt19937_64 rng(12);
  auto best_of = [](const std::vector<float>& s) {
    return static_cast<int>(std::max_element(s.begin(), s.begin() + 5) - s.begin());
  };
  // Fresh transitions every step (as an agent would collect them), so the net must generalise.
  auto store = [&](int n) {
    for (int i = 0; i < n; ++i) {
      const auto s = RandomState(rng);
      const int a = static_cast<int>(rng() % 5);
      learner.Store(s, a, s[a], RandomState(rng));
    }
  };
  store(64);
  std::vector<float> losses;
  for (int step = 0; step < 1500; ++step) {
    store(16);
    losses.push_back(*learner.Learn());
  }
  const double first = std::accumulate(losses.begin(), losses.begin() + 20, 0.0) / 20;
  const double last = std::accumulate(losses.end() - 20, losses.end(), 0.0) / 20;
  EXPECT_LT(last, 0.2 * first) << first << " -> " << last;
  int correct = 0;
  for (int i = 0; i < 500; ++i) {
    const auto s = RandomState(rng);
    correct += learner.GreedyAction(s.data()) == best_of(s);
  }
  EXPECT_GT(correct, 350) << "greedy action right " << correct << " of 500; chance is 100";
}

// Save → load → continue equals never saving, bit for bit (through a real file).
TEST(DqnLearner, SaveLoadContinueIsBitIdentical) {
  LearnerConfig c = SmallConfig();
  c.target_period = 4;
  c.adam.learning_rate = 1e-3;
  DqnLearner a(c, 21);
  FillBuffer(a, 120, 22);
  for (int i = 0; i < 6; ++i) a.Learn();
  TensorMap saved;
  a.SaveTensors("agent3", saved);
  EXPECT_TRUE(saved.tensors.count("agent3.online.trunk0.weight"));
  EXPECT_EQ(saved.tensors.at("agent3.online.trunk0.weight").shape,
            (std::vector<std::int64_t>{64, 64}));
  EXPECT_EQ(saved.tensors.at("agent3.online.advantage2.weight").shape,
            (std::vector<std::int64_t>{5, 64}));
  EXPECT_EQ(saved.tensors.at("agent3.replay.state").shape, (std::vector<std::int64_t>{200, 64}));
  const std::string path =
      (std::filesystem::temp_directory_path() / "fwuav_nn_learner_test.safetensors").string();
  WriteSafetensors(path, saved);
  const TensorMap loaded = ReadSafetensors(path);
  std::filesystem::remove(path);

  DqnLearner b(c, 999);  // different seed: everything must come from the file
  b.LoadTensors("agent3", loaded);
  EXPECT_TRUE(SameParameters(a.online(), b.online()));
  EXPECT_TRUE(SameParameters(a.target(), b.target()));
  EXPECT_EQ(a.rng(), b.rng());
  EXPECT_TRUE(std::equal(a.adam().m().begin(), a.adam().m().end(), b.adam().m().begin()));
  EXPECT_TRUE(std::equal(a.adam().v().begin(), a.adam().v().end(), b.adam().v().begin()));
  EXPECT_EQ(a.adam().step(), b.adam().step());
  EXPECT_TRUE(std::equal(a.replay().states().begin(), a.replay().states().end(),
                         b.replay().states().begin()));
  EXPECT_TRUE(std::equal(a.replay().next_states().begin(), a.replay().next_states().end(),
                         b.replay().next_states().begin()));
  EXPECT_TRUE(std::equal(a.replay().rewards().begin(), a.replay().rewards().end(),
                         b.replay().rewards().begin()));
  EXPECT_TRUE(std::equal(a.replay().actions().begin(), a.replay().actions().end(),
                         b.replay().actions().begin()));
  EXPECT_EQ(a.replay().size(), b.replay().size());
  EXPECT_EQ(a.replay().write_position(), b.replay().write_position());
  // Continue both with the same new data.
  for (DqnLearner* l : {&a, &b}) FillBuffer(*l, 150, 23);  // wraps the FIFO
  for (int i = 0; i < 9; ++i) {
    const auto la = a.Learn();
    const auto lb = b.Learn();
    ASSERT_TRUE(la.has_value() && lb.has_value());
    EXPECT_EQ(*la, *lb) << i;
  }
  EXPECT_TRUE(SameParameters(a.online(), b.online()));
  EXPECT_TRUE(SameParameters(a.target(), b.target()));
  EXPECT_TRUE(std::equal(a.adam().m().begin(), a.adam().m().end(), b.adam().m().begin()));
  EXPECT_TRUE(std::equal(a.adam().v().begin(), a.adam().v().end(), b.adam().v().begin()));
  EXPECT_EQ(a.adam().step(), b.adam().step());
  EXPECT_EQ(a.gradient_steps(), b.gradient_steps());
  EXPECT_EQ(a.target_syncs(), b.target_syncs());
  EXPECT_EQ(a.replay().write_position(), b.replay().write_position());
}

TEST(DqnLearner, LoadingAnotherShapeNamesTheTensorAndBothShapes) {
  DqnLearner a(SmallConfig(), 1);
  TensorMap saved;
  a.SaveTensors("agent0", saved);
  LearnerConfig other = SmallConfig();
  other.shape.trunk = {32, 64, 64, 64};
  DqnLearner b(other, 2);
  const std::vector<float> before(b.online().parameters().begin(), b.online().parameters().end());
  try {
    b.LoadTensors("agent0", saved);
    FAIL() << "no FormatError";
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("agent0.online.trunk0.weight"), std::string::npos) << what;
    EXPECT_NE(what.find("[32, 64]"), std::string::npos) << what;
    EXPECT_NE(what.find("[64, 64]"), std::string::npos) << what;
  }
  EXPECT_TRUE(std::equal(before.begin(), before.end(), b.online().parameters().begin()));
  // Missing tensors and a broken RNG state are FormatErrors too.
  EXPECT_THROW(b.LoadTensors("agent9", saved), FormatError);
  TensorMap broken = saved;
  broken.metadata["agent0.rng"] = "not a state";
  DqnLearner c(SmallConfig(), 3);
  EXPECT_THROW(c.LoadTensors("agent0", broken), FormatError);
  broken = saved;
  broken.tensors["agent0.replay.size"] = Tensor::ScalarI64(-4);
  EXPECT_THROW(c.LoadTensors("agent0", broken), FormatError);
}

TEST(DqnLearner, LearnAllIsIndependentOfThreadCount) {
  auto run = [](int threads) {
    std::vector<std::unique_ptr<DqnLearner>> learners;
    std::vector<DqnLearner*> ptrs;
    for (int i = 0; i < 5; ++i) {
      learners.push_back(std::make_unique<DqnLearner>(SmallConfig(), 100 + i));
      FillBuffer(*learners.back(), 80, 200 + i);
      ptrs.push_back(learners.back().get());
    }
    std::vector<std::optional<float>> losses(5);
    for (int step = 0; step < 4; ++step) LearnAll(ptrs, threads, losses);
    std::vector<float> all;
    for (auto& l : learners) {
      all.insert(all.end(), l->online().parameters().begin(), l->online().parameters().end());
    }
    for (auto& l : losses) all.push_back(*l);
    return all;
  };
  const auto one = run(1);
  EXPECT_EQ(one, run(2));
  EXPECT_EQ(one, run(3));
}

TEST(DqnLearner, LearnDoesNotAllocateAfterWarmup) {
  if (!kCountingMallocs) GTEST_SKIP() << "malloc is AddressSanitizer's";
  LearnerConfig c;  // paper sizes: batch 1000, capacity 5000
  DqnLearner learner(c, 1);
  FillBuffer(learner, 1000, 2);
  ASSERT_TRUE(learner.Learn().has_value());  // warm-up
  std::vector<float> s(64, 0.1f);
  g_mallocs = 0;
  g_count_mallocs = true;
  for (int i = 0; i < 3; ++i) {
    learner.Learn();
    learner.GreedyAction(s.data());
  }
  g_count_mallocs = false;
  EXPECT_EQ(g_mallocs.load(), 0);
}

TEST(DqnLearner, ConfigValidation) {
  LearnerConfig bad;
  bad.batch_size = 0;
  EXPECT_THROW(DqnLearner(bad, 1), std::invalid_argument);
  DqnLearner learner(SmallConfig(), 1);
  std::vector<float> s(64);
  EXPECT_THROW(learner.Store(s, 5, 0, s), std::invalid_argument);
}

}  // namespace
}  // namespace fwuav
