#include "nn/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fwuav {

void AdamParams::Validate() const {
  auto fail = [](const char* key, double value) {
    throw std::invalid_argument(std::string("AdamParams.") + key +
                                " out of range: " + std::to_string(value));
  };
  if (!(learning_rate > 0) || !std::isfinite(learning_rate)) fail("learning_rate", learning_rate);
  if (!(beta1 >= 0 && beta1 < 1)) fail("beta1", beta1);
  if (!(beta2 >= 0 && beta2 < 1)) fail("beta2", beta2);
  if (!(epsilon > 0) || !std::isfinite(epsilon)) fail("epsilon", epsilon);
}

Adam::Adam(std::size_t num_parameters, const AdamParams& params)
    : params_(params), m_(num_parameters, 0.0f), v_(num_parameters, 0.0f) {
  params_.Validate();
}

void Adam::Step(std::span<float> parameters, std::span<const float> gradients) {
  if (parameters.size() != m_.size() || gradients.size() != m_.size()) {
    throw std::invalid_argument(
        "Adam::Step: expected " + std::to_string(m_.size()) + " parameters and gradients, got " +
        std::to_string(parameters.size()) + " and " + std::to_string(gradients.size()));
  }
  ++step_;
  // 1 − β in double, then rounded: (1.0f − 0.999f) would be off by 1.3e-5 relative.
  const float b1 = static_cast<float>(params_.beta1);
  const float b2 = static_cast<float>(params_.beta2);
  const float one_minus_b1 = static_cast<float>(1.0 - params_.beta1);
  const float one_minus_b2 = static_cast<float>(1.0 - params_.beta2);
  // Bias corrections folded into the step size (in double, then rounded once):
  //   θ ← θ − α_t · m / (sqrt(v) + ε̂),  α_t = lr · sqrt(1 − β2^t) / (1 − β1^t),
  //   ε̂ = ε · sqrt(1 − β2^t), which equals the textbook form above exactly in real arithmetic.
  const double t = static_cast<double>(step_);
  const double c1 = 1.0 - std::pow(params_.beta1, t);
  const double c2 = 1.0 - std::pow(params_.beta2, t);
  const float alpha = static_cast<float>(params_.learning_rate * std::sqrt(c2) / c1);
  const float eps = static_cast<float>(params_.epsilon * std::sqrt(c2));
  // A plain loop, vectorised by the compiler (adam.cc is built with -fno-math-errno so that
  // std::sqrt vectorises): every element takes the same instruction sequence whatever the
  // buffers' alignment, so results are reproducible bit for bit.
  float* __restrict theta = parameters.data();
  const float* __restrict g = gradients.data();
  float* __restrict m = m_.data();
  float* __restrict v = v_.data();
  const std::size_t n = m_.size();
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = b1 * m[i] + one_minus_b1 * g[i];
    v[i] = b2 * v[i] + one_minus_b2 * g[i] * g[i];
    theta[i] -= alpha * m[i] / (std::sqrt(v[i]) + eps);
  }
}

}  // namespace fwuav
