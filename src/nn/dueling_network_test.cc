#include "nn/dueling_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace fwuav {
namespace {

template <typename Scalar>
std::vector<Scalar> RandomVector(std::size_t n, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<Scalar> v(n);
  for (Scalar& x : v) x = static_cast<Scalar>(u(rng));
  return v;
}

// L(θ) = Σ_{a, j} c(a, j) Q(a, j) for fixed random c, so dL/dQ = c.
double Loss(DuelingNetworkT<double>& net, const std::vector<double>& x, int batch,
            const std::vector<double>& c) {
  const double* q = net.Forward(x.data(), batch);
  double sum = 0;
  for (std::size_t i = 0; i < c.size(); ++i) sum += c[i] * q[i];
  return sum;
}

// Central finite differences, double precision, step h = 1e-6: the truncation error is
// O(h² · L''') ≈ 1e-12 and the rounding error O(ε·|L| / h) ≈ 1e-10, so analytic and numeric
// gradients must agree to 1e-7 (absolute) + 1e-6 (relative), for EVERY parameter.
void CheckGradients(const NetworkShape& shape, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  DuelingNetworkT<double> net(shape);
  net.Initialize(rng);
  // Non-zero biases so that every bias matters and ReLU kinks are generic.
  for (const DenseLayer& layer : net.layers()) {
    auto b = RandomVector<double>(layer.out, rng, 0.1);
    std::copy(b.begin(), b.end(), net.parameters().begin() + layer.bias_offset);
  }
  const int batch = 5;
  const auto x = RandomVector<double>(static_cast<std::size_t>(shape.input_size) * batch, rng);
  const auto c = RandomVector<double>(static_cast<std::size_t>(shape.num_actions) * batch, rng);
  Loss(net, x, batch, c);
  net.Backward(c.data(), batch);
  const std::vector<double> analytic(net.gradients().begin(), net.gradients().end());
  constexpr double h = 1e-6;
  for (const DenseLayer& layer : net.layers()) {
    const std::ptrdiff_t end = layer.bias_offset + layer.out;
    for (std::ptrdiff_t i = layer.weight_offset; i < end; ++i) {
      double& theta = net.parameters()[i];
      const double saved = theta;
      theta = saved + h;
      const double plus = Loss(net, x, batch, c);
      theta = saved - h;
      const double minus = Loss(net, x, batch, c);
      theta = saved;
      const double numeric = (plus - minus) / (2 * h);
      ASSERT_NEAR(analytic[i], numeric, 1e-7 + 1e-6 * std::abs(numeric))
          << layer.name << (i < layer.bias_offset ? ".weight[" : ".bias[")
          << (i < layer.bias_offset ? i - layer.weight_offset : i - layer.bias_offset) << "]";
    }
  }
}

NetworkShape SmallShape(bool relu_outputs) {
  NetworkShape s;
  s.input_size = 6;
  s.trunk = {5, 4, 7};
  s.value = {3, 4};
  s.advantage = {6, 3};
  s.num_actions = 3;
  s.relu_stream_outputs = relu_outputs;
  return s;
}

TEST(DuelingNetwork, BackwardMatchesFiniteDifferencesForEveryParameter) {
  CheckGradients(SmallShape(false), 11);
}

TEST(DuelingNetwork, BackwardMatchesFiniteDifferencesWithReluStreamOutputs) {
  CheckGradients(SmallShape(true), 12);
}

TEST(DuelingNetwork, BackwardMatchesFiniteDifferencesWithoutTrunk) {
  NetworkShape s = SmallShape(false);
  s.trunk = {};
  CheckGradients(s, 13);
}

// The float network of the paper's shape (AVX-512 kernels where compiled) against the double
// one with the same parameters: Q and every gradient agree to float rounding (sums of 64–1000
// products: 1e-4 relative to the largest gradient of the tensor).
TEST(DuelingNetwork, FloatPaperShapeMatchesDoubleNetwork) {
  const NetworkShape shape;  // paper defaults
  std::mt19937_64 rng(5);
  DuelingNetworkT<float> f(shape);
  f.Initialize(rng);
  DuelingNetworkT<double> d(shape);
  for (std::size_t i = 0; i < f.num_parameters(); ++i) d.parameters()[i] = f.parameters()[i];
  const int batch = 333;
  auto xf = RandomVector<float>(static_cast<std::size_t>(64) * batch, rng);
  auto cf = RandomVector<float>(static_cast<std::size_t>(5) * batch, rng);
  std::vector<double> xd(xf.begin(), xf.end()), cd(cf.begin(), cf.end());
  const float* qf = f.Forward(xf.data(), batch);
  const double* qd = d.Forward(xd.data(), batch);
  for (int i = 0; i < 5 * batch; ++i) ASSERT_NEAR(qf[i], qd[i], 1e-4 * (1 + std::abs(qd[i])));
  f.Backward(cf.data(), batch);
  d.Backward(cd.data(), batch);
  for (const DenseLayer& layer : f.layers()) {
    const std::ptrdiff_t end = layer.bias_offset + layer.out;
    double scale = 0;
    for (std::ptrdiff_t i = layer.weight_offset; i < end; ++i) {
      scale = std::max(scale, std::abs(d.gradients()[i]));
    }
    ASSERT_GT(scale, 0) << layer.name;
    for (std::ptrdiff_t i = layer.weight_offset; i < end; ++i) {
      ASSERT_NEAR(f.gradients()[i], d.gradients()[i], 1e-4 * scale) << layer.name << " " << i;
    }
  }
}

// Hand check of the per-sample dueling mean. No trunk; V = w_v · x, A = W_a x, input size 2.
//   w_v = (10, 0), W_a columns (1, 2, 3) and (0, 0, 6); biases 0.
//   Sample 1, x = (1, 0): V = 10, A = (1, 2, 3), mean 2 → Q = (9, 10, 11).
//   Sample 2, x = (0, 1): V = 0,  A = (0, 0, 6), mean 2 → Q = (−2, −2, 4).
// (A mean over the whole batch, 14/6, would give Q = (8.67, 9.67, 10.67) and (−2.33, …).)
TEST(DuelingNetwork, DuelingMeanIsPerSample) {
  NetworkShape s;
  s.input_size = 2;
  s.trunk = {};
  s.value = {};
  s.advantage = {};
  s.num_actions = 3;
  DuelingNetwork net(s);
  ASSERT_EQ(net.layers().size(), 2u);
  const DenseLayer& v = net.layers()[0];
  const DenseLayer& a = net.layers()[1];
  ASSERT_EQ(v.name, "value0");
  ASSERT_EQ(a.name, "advantage0");
  auto p = net.parameters();
  std::fill(p.begin(), p.end(), 0.0f);
  p[v.weight_offset + 0] = 10.0f;          // W_v(0, 0)
  const float wa[6] = {1, 2, 3, 0, 0, 6};  // column-major 3 x 2
  std::copy(wa, wa + 6, p.begin() + a.weight_offset);
  const float x[4] = {1, 0, 0, 1};
  const float* q = net.Forward(x, 2);
  const float want[6] = {9, 10, 11, -2, -2, 4};
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(q[i], want[i]) << i;
  // Backward of the combination: dL/dQ = e_0 for sample 1 only →
  // dV = 1, dA = (1 − 1/3, −1/3, −1/3); dW_v = dV xᵀ = (1, 0).
  const float dq[6] = {1, 0, 0, 0, 0, 0};
  net.Backward(dq, 2);
  auto g = net.gradients();
  EXPECT_FLOAT_EQ(g[v.weight_offset + 0], 1.0f);
  EXPECT_FLOAT_EQ(g[v.weight_offset + 1], 0.0f);
  EXPECT_FLOAT_EQ(g[a.weight_offset + 0], 2.0f / 3);
  EXPECT_FLOAT_EQ(g[a.weight_offset + 1], -1.0f / 3);
  EXPECT_FLOAT_EQ(g[a.weight_offset + 2], -1.0f / 3);
  for (int i = 3; i < 6; ++i) EXPECT_FLOAT_EQ(g[a.weight_offset + i], 0.0f);
}

TEST(DuelingNetwork, PaperShapeLayersAndParameterCount) {
  DuelingNetwork net{NetworkShape{}};
  const std::vector<std::string> names = {"trunk0",     "trunk1",    "trunk2", "trunk3",
                                          "value0",     "value1",    "value2", "advantage0",
                                          "advantage1", "advantage2"};
  ASSERT_EQ(net.layers().size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(net.layers()[i].name, names[i]);
  // 4·(64·64+64) + 2·(64·64+64) + (64+1) + 2·(64·64+64) + (64·5+5)
  //   = 16 640 + 8 320 + 65 + 8 320 + 325 = 33 670.
  EXPECT_EQ(net.num_parameters(), 33670u);
  EXPECT_FALSE(net.layers()[6].relu);
  EXPECT_FALSE(net.layers()[9].relu);
  NetworkShape literal;
  literal.relu_stream_outputs = true;
  DuelingNetwork net2(literal);
  EXPECT_TRUE(net2.layers()[6].relu);
  EXPECT_TRUE(net2.layers()[9].relu);
}

TEST(DuelingNetwork, InitializationIsSeededAndWithinLimits) {
  std::mt19937_64 r1(7), r2(7), r3(8);
  DuelingNetwork a{NetworkShape{}}, b{NetworkShape{}}, c{NetworkShape{}};
  a.Initialize(r1);
  b.Initialize(r2);
  c.Initialize(r3);
  EXPECT_TRUE(std::equal(a.parameters().begin(), a.parameters().end(), b.parameters().begin()));
  EXPECT_FALSE(std::equal(a.parameters().begin(), a.parameters().end(), c.parameters().begin()));
  for (const DenseLayer& layer : a.layers()) {
    const double limit =
        layer.relu ? std::sqrt(6.0 / layer.in) : std::sqrt(6.0 / (layer.in + layer.out));
    double max_abs = 0;
    for (int i = 0; i < layer.in * layer.out; ++i) {
      max_abs = std::max(max_abs, double{std::abs(a.parameters()[layer.weight_offset + i])});
    }
    EXPECT_LE(max_abs, limit) << layer.name;
    EXPECT_GT(max_abs, 0.9 * limit) << layer.name;  // the range is actually used
    for (int i = 0; i < layer.out; ++i) EXPECT_EQ(a.parameters()[layer.bias_offset + i], 0.0f);
  }
}

TEST(DuelingNetwork, CopiesAreDeep) {
  std::mt19937_64 rng(3);
  DuelingNetwork online{NetworkShape{}};
  online.Initialize(rng);
  DuelingNetwork target = online;  // copy construction
  DuelingNetwork assigned{NetworkShape{}};
  assigned = online;  // copy assignment
  ASSERT_NE(target.parameters().data(), online.parameters().data());
  ASSERT_NE(assigned.parameters().data(), online.parameters().data());
  const std::vector<float> before(online.parameters().begin(), online.parameters().end());
  for (float& p : online.parameters()) p += 1.0f;
  EXPECT_TRUE(std::equal(before.begin(), before.end(), target.parameters().begin()));
  EXPECT_TRUE(std::equal(before.begin(), before.end(), assigned.parameters().begin()));
  // Forward passes of the copy do not disturb the original's outputs.
  std::vector<float> x(64 * 3, 0.5f);
  const std::vector<float> q_online(online.Forward(x.data(), 3), online.Forward(x.data(), 3) + 15);
  target.Forward(x.data(), 3);
  const float* q_again = online.Forward(x.data(), 3);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(q_again[i], q_online[i]);
}

TEST(DuelingNetwork, SingleSampleForwardEqualsBatchColumn) {
  std::mt19937_64 rng(4);
  DuelingNetwork net{NetworkShape{}};
  net.Initialize(rng);
  auto x = RandomVector<float>(64 * 10, rng);
  const std::vector<float> q_batch(net.Forward(x.data(), 10), net.Forward(x.data(), 10) + 50);
  for (int j = 0; j < 10; ++j) {
    const float* q = net.Forward(x.data() + 64 * j, 1);
    for (int a = 0; a < 5; ++a) EXPECT_NEAR(q[a], q_batch[j * 5 + a], 1e-5);
  }
}

TEST(DuelingNetwork, RejectsBadShapesAndBatches) {
  NetworkShape s;
  s.trunk = {64, 0};
  EXPECT_THROW(DuelingNetwork{s}, std::invalid_argument);
  s = {};
  s.num_actions = 0;
  EXPECT_THROW(DuelingNetwork{s}, std::invalid_argument);
  DuelingNetwork net{NetworkShape{}};
  std::vector<float> x(64 * 2), dq(5 * 3);
  EXPECT_THROW(net.Backward(dq.data(), 1), std::invalid_argument);  // no Forward yet
  net.Forward(x.data(), 2);
  EXPECT_THROW(net.Backward(dq.data(), 3), std::invalid_argument);
}

}  // namespace
}  // namespace fwuav
