#include "nn/dqn_learner.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#ifdef FWUAV_WITH_OPENBLAS
extern "C" void openblas_set_num_threads(int) __attribute__((weak));
#endif

namespace fwuav {
namespace {

void Require(bool ok, const char* key, double value) {
  if (!ok) {
    std::ostringstream message;
    message << "LearnerConfig." << key << " out of range: " << value;
    throw std::invalid_argument(message.str());
  }
}

std::string Join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

// A layer's weight (out x in, column-major) as a row-major [out, in] tensor, and back.
Tensor WeightTensor(const DenseLayer& layer, const float* values) {
  std::vector<float> row_major(static_cast<std::size_t>(layer.out) * layer.in);
  for (int o = 0; o < layer.out; ++o) {
    for (int i = 0; i < layer.in; ++i) {
      row_major[static_cast<std::size_t>(o) * layer.in + i] =
          values[static_cast<std::size_t>(i) * layer.out + o];
    }
  }
  return Tensor::F32({layer.out, layer.in}, row_major);
}

// Checks dtype and shape; throws FormatError naming the tensor and both shapes.
const Tensor& Expect(const TensorMap& in, const std::string& name, DType dtype,
                     std::vector<std::int64_t> shape) {
  const Tensor& t = in.at(name);
  if (t.dtype != dtype || t.shape != shape) {
    throw FormatError("tensor '" + name + "': expected " + DTypeName(dtype) + " " +
                      ShapeString(shape) + ", got " + DTypeName(t.dtype) + " " +
                      ShapeString(t.shape));
  }
  return t;
}

// Saves the flat parameter-order vector `values` as per-layer tensors `group.<layer>.*`.
void SaveLayered(const std::vector<DenseLayer>& layers, std::span<const float> values,
                 const std::string& group, TensorMap& out) {
  for (const DenseLayer& layer : layers) {
    out.tensors[Join(group, layer.name + ".weight")] =
        WeightTensor(layer, values.data() + layer.weight_offset);
    out.tensors[Join(group, layer.name + ".bias")] = Tensor::F32(
        {layer.out}, values.subspan(static_cast<std::size_t>(layer.bias_offset), layer.out));
  }
}

void LoadLayered(const std::vector<DenseLayer>& layers, const TensorMap& in,
                 const std::string& group, std::span<float> values) {
  for (const DenseLayer& layer : layers) {
    const std::vector<float> w =
        Expect(in, Join(group, layer.name + ".weight"), DType::kF32, {layer.out, layer.in}).ToF32();
    for (int o = 0; o < layer.out; ++o) {
      for (int i = 0; i < layer.in; ++i) {
        values[layer.weight_offset + static_cast<std::ptrdiff_t>(i) * layer.out + o] =
            w[static_cast<std::size_t>(o) * layer.in + i];
      }
    }
    const std::vector<float> b =
        Expect(in, Join(group, layer.name + ".bias"), DType::kF32, {layer.out}).ToF32();
    std::copy(b.begin(), b.end(), values.begin() + layer.bias_offset);
  }
}

std::int64_t LoadScalar(const TensorMap& in, const std::string& name) {
  return Expect(in, name, DType::kI64, {}).ToI64()[0];
}

std::string ConfigJson(const LearnerConfig& c) {
  nlohmann::json j = {
      {"input_size", c.shape.input_size},
      {"trunk", c.shape.trunk},
      {"value", c.shape.value},
      {"advantage", c.shape.advantage},
      {"num_actions", c.shape.num_actions},
      {"relu_stream_outputs", c.shape.relu_stream_outputs},
      {"learning_rate", c.adam.learning_rate},
      {"adam_beta1", c.adam.beta1},
      {"adam_beta2", c.adam.beta2},
      {"adam_epsilon", c.adam.epsilon},
      {"discount", c.discount},
      {"batch_size", c.batch_size},
      {"replay_capacity", c.replay_capacity},
      {"warmup_transitions", c.warmup_transitions},
      {"target_period", c.target_period},
      {"target_tau", c.target_tau},
      {"loss", c.loss == LossKind::kMse ? "mse" : "huber"},
      {"huber_delta", c.huber_delta},
  };
  return j.dump();
}

}  // namespace

void LearnerConfig::Validate() const {
  shape.Validate();
  adam.Validate();
  Require(discount >= 0 && discount <= 1, "discount", discount);
  Require(batch_size > 0, "batch_size", batch_size);
  Require(replay_capacity > 0, "replay_capacity", replay_capacity);
  Require(warmup_transitions >= 1, "warmup_transitions", warmup_transitions);
  Require(target_period > 0, "target_period", target_period);
  Require(target_tau >= 0 && target_tau <= 1, "target_tau", target_tau);
  Require(huber_delta > 0 && std::isfinite(huber_delta), "huber_delta", huber_delta);
}

DqnLearner::DqnLearner(const LearnerConfig& config, std::uint64_t seed)
    : config_((config.Validate(), config)),
      rng_(seed),
      online_(config.shape),
      target_(config.shape),
      adam_(online_.num_parameters(), config.adam),
      replay_(config.replay_capacity, config.shape.input_size) {
  online_.Initialize(rng_);
  target_ = online_;
  const int b = config_.batch_size;
  const int s = config_.shape.input_size;
  const int a = config_.shape.num_actions;
  const int block = std::min(b, kLearnBlock);
  online_.Reserve(block, block);
  target_.Reserve(block, 0);
  indices_.assign(b, 0);
  inputs_.assign(static_cast<std::size_t>(s) * 2 * block, 0.0f);
  actions_.assign(b, 0);
  rewards_.assign(b, 0.0f);
  best_.assign(block, 0);
  targets_.assign(block, 0.0f);
  dloss_dq_.assign(static_cast<std::size_t>(a) * block, 0.0f);
  q_single_.assign(a, 0.0f);
}

int DqnLearner::GreedyAction(const float* state) {
  QValues(state, q_single_.data());
  return static_cast<int>(std::max_element(q_single_.begin(), q_single_.end()) - q_single_.begin());
}

void DqnLearner::QValues(const float* state, float* q) {
  const float* out = online_.Forward(state, 1);
  std::copy_n(out, config_.shape.num_actions, q);
}

void DqnLearner::Store(std::span<const float> state, int action, float reward,
                       std::span<const float> next_state) {
  if (action < 0 || action >= config_.shape.num_actions) {
    throw std::invalid_argument("DqnLearner::Store: action " + std::to_string(action) +
                                " outside [0, " + std::to_string(config_.shape.num_actions) + ")");
  }
  replay_.Add(state, action, reward, next_state);
}

std::optional<float> DqnLearner::Learn() {
  if (replay_.size() < config_.warmup_transitions) return std::nullopt;
  const int b = config_.batch_size;
  const int s = config_.shape.input_size;
  const int na = config_.shape.num_actions;
  replay_.SampleIndices(rng_, indices_);

  // The loss of sample j needs only Q_online(s_j), Q_online(s'_j) and Q_target(s'_j), so the
  // whole step runs over blocks of kLearnBlock samples: gather the block, forward it, its loss
  // gradient, backward with the gradients accumulated over blocks. A block's activations stay in
  // L1/L2 from one layer to the next, where the whole batch's (3 MB) would go through L3, which
  // two cores share: 10 agents on 2 threads went from 829-851 to 981-1011 agent-updates/s
  // (bench/ddqn_bench.cc).
  // Blocks are a multiple of 64 columns, so the gradients equal bit for bit those of one pass
  // over the batch (gemm.h; tested).
  const float gamma = static_cast<float>(config_.discount);
  const float delta = static_cast<float>(config_.huber_delta);
  const float inv_b = 1.0f / static_cast<float>(b);
  const int block = std::min(b, kLearnBlock);
  double loss = 0.0;
  for (int j0 = 0; j0 < b; j0 += block) {
    const int nb = std::min(block, b - j0);
    float* states = inputs_.data();
    float* next_states = inputs_.data() + static_cast<std::size_t>(s) * block;
    replay_.Gather(std::span<const int>(indices_).subspan(j0, nb), states, next_states,
                   actions_.data() + j0, rewards_.data() + j0);

    // Double-DQN target y = r + γ Q_target(s', argmax_a Q_online(s', a)).
    const float* q_next_online = online_.Forward(next_states, nb);
    for (int j = 0; j < nb; ++j) {
      const float* qn = q_next_online + static_cast<std::size_t>(j) * na;
      best_[j] = static_cast<int>(std::max_element(qn, qn + na) - qn);
    }
    const float* q_next_target = target_.Forward(next_states, nb);
    for (int j = 0; j < nb; ++j) {
      targets_[j] =
          rewards_[j0 + j] + gamma * q_next_target[static_cast<std::size_t>(j) * na + best_[j]];
    }
    // The online pass on s last: Backward uses its activations.
    const float* q_online = online_.Forward(states, nb);
    std::fill_n(dloss_dq_.begin(), static_cast<std::size_t>(na) * nb, 0.0f);
    for (int j = 0; j < nb; ++j) {
      const std::size_t taken = static_cast<std::size_t>(j) * na + actions_[j0 + j];
      const float diff = q_online[taken] - targets_[j];
      if (config_.loss == LossKind::kMse) {
        // L = mean (Q − y)²,  dL/dQ = 2 (Q − y) / B.
        loss += static_cast<double>(diff) * diff;
        dloss_dq_[taken] = 2.0f * diff * inv_b;
      } else if (std::abs(diff) <= delta) {
        // Huber: ½ d² for |d| <= δ, dL/dQ = d / B.
        loss += 0.5 * static_cast<double>(diff) * diff;
        dloss_dq_[taken] = diff * inv_b;
      } else {
        // Huber: δ (|d| − ½ δ) beyond, dL/dQ = δ sign(d) / B.
        loss += static_cast<double>(delta) * (std::abs(diff) - 0.5 * delta);
        dloss_dq_[taken] = std::copysign(delta, diff) * inv_b;
      }
    }
    online_.Backward(dloss_dq_.data(), nb, /*accumulate_gradients=*/j0 > 0);
  }
  adam_.Step(online_.parameters(), online_.gradients());

  ++gradient_steps_;
  if (config_.target_tau > 0) {
    PolyakTarget();
  } else if (gradient_steps_ % config_.target_period == 0) {
    SyncTarget();
  }
  return static_cast<float>(loss / b);
}

void DqnLearner::SyncTarget() {
  target_ = online_;
  ++target_syncs_;
}

void DqnLearner::PolyakTarget() {
  const float tau = static_cast<float>(config_.target_tau);
  const float keep = 1.0f - tau;
  const std::span<const float> online = online_.parameters();
  const std::span<float> target = target_.parameters();
  for (std::size_t k = 0; k < target.size(); ++k) target[k] = tau * online[k] + keep * target[k];
}

void DqnLearner::SaveTensors(const std::string& prefix, TensorMap& out) const {
  const auto& layers = online_.layers();
  SaveLayered(layers, online_.parameters(), Join(prefix, "online"), out);
  SaveLayered(layers, target_.parameters(), Join(prefix, "target"), out);
  SaveLayered(layers, adam_.m(), Join(prefix, "adam.m"), out);
  SaveLayered(layers, adam_.v(), Join(prefix, "adam.v"), out);
  out.tensors[Join(prefix, "adam.step")] = Tensor::ScalarI64(adam_.step());
  const std::int64_t c = replay_.capacity();
  const std::int64_t s = replay_.state_size();
  out.tensors[Join(prefix, "replay.state")] = Tensor::F32({c, s}, replay_.states());
  out.tensors[Join(prefix, "replay.next_state")] = Tensor::F32({c, s}, replay_.next_states());
  const std::vector<std::int64_t> actions(replay_.actions().begin(), replay_.actions().end());
  out.tensors[Join(prefix, "replay.action")] = Tensor::I64({c}, actions);
  out.tensors[Join(prefix, "replay.reward")] = Tensor::F32({c}, replay_.rewards());
  out.tensors[Join(prefix, "replay.size")] = Tensor::ScalarI64(replay_.size());
  out.tensors[Join(prefix, "replay.write_position")] = Tensor::ScalarI64(replay_.write_position());
  out.tensors[Join(prefix, "gradient_steps")] = Tensor::ScalarI64(gradient_steps_);
  out.tensors[Join(prefix, "target_syncs")] = Tensor::ScalarI64(target_syncs_);
  std::ostringstream rng_text;
  rng_text << rng_;
  out.metadata[Join(prefix, "rng")] = rng_text.str();
  out.metadata[Join(prefix, "config")] = ConfigJson(config_);
}

void DqnLearner::LoadTensors(const std::string& prefix, const TensorMap& in) {
  // Stage into a copy so that a throw leaves *this unchanged.
  DqnLearner staged = *this;
  const auto& layers = online_.layers();
  LoadLayered(layers, in, Join(prefix, "online"), staged.online_.parameters());
  LoadLayered(layers, in, Join(prefix, "target"), staged.target_.parameters());
  LoadLayered(layers, in, Join(prefix, "adam.m"), staged.adam_.m());
  LoadLayered(layers, in, Join(prefix, "adam.v"), staged.adam_.v());
  const std::int64_t adam_step = LoadScalar(in, Join(prefix, "adam.step"));
  if (adam_step < 0) throw FormatError("tensor '" + Join(prefix, "adam.step") + "' negative");
  staged.adam_.set_step(adam_step);

  const std::int64_t c = replay_.capacity();
  const std::int64_t s = replay_.state_size();
  const std::vector<float> states =
      Expect(in, Join(prefix, "replay.state"), DType::kF32, {c, s}).ToF32();
  const std::vector<float> next_states =
      Expect(in, Join(prefix, "replay.next_state"), DType::kF32, {c, s}).ToF32();
  const std::vector<std::int64_t> actions =
      Expect(in, Join(prefix, "replay.action"), DType::kI64, {c}).ToI64();
  const std::vector<float> rewards =
      Expect(in, Join(prefix, "replay.reward"), DType::kF32, {c}).ToF32();
  for (std::int64_t a : actions) {
    if (a < 0 || a >= config_.shape.num_actions) {
      throw FormatError("tensor '" + Join(prefix, "replay.action") + "': action " +
                        std::to_string(a) + " outside [0, " +
                        std::to_string(config_.shape.num_actions) + ")");
    }
  }
  std::copy(states.begin(), states.end(), staged.replay_.states().begin());
  std::copy(next_states.begin(), next_states.end(), staged.replay_.next_states().begin());
  std::copy(actions.begin(), actions.end(), staged.replay_.actions().begin());
  std::copy(rewards.begin(), rewards.end(), staged.replay_.rewards().begin());
  const std::int64_t size = LoadScalar(in, Join(prefix, "replay.size"));
  const std::int64_t write_position = LoadScalar(in, Join(prefix, "replay.write_position"));
  try {
    if (size < 0 || size > c || write_position < 0 || write_position >= c) {
      throw std::invalid_argument("out of range");
    }
    staged.replay_.RestorePosition(static_cast<int>(size), static_cast<int>(write_position));
  } catch (const std::invalid_argument&) {
    throw FormatError("replay size " + std::to_string(size) + " and write position " +
                      std::to_string(write_position) + " inconsistent with capacity " +
                      std::to_string(c) + " (tensors '" + Join(prefix, "replay.size") + "', '" +
                      Join(prefix, "replay.write_position") + "')");
  }
  staged.gradient_steps_ = LoadScalar(in, Join(prefix, "gradient_steps"));
  staged.target_syncs_ = LoadScalar(in, Join(prefix, "target_syncs"));
  if (staged.gradient_steps_ < 0 || staged.target_syncs_ < 0) {
    throw FormatError("negative step counters under '" + prefix + "'");
  }
  std::istringstream rng_text(in.meta(Join(prefix, "rng")));
  rng_text >> staged.rng_;
  if (rng_text.fail()) {
    throw FormatError("metadata '" + Join(prefix, "rng") + "' is not a std::mt19937_64 state");
  }
  *this = std::move(staged);
}

void LearnAll(std::span<DqnLearner* const> learners, int threads,
              std::span<std::optional<float>> losses) {
  if (!losses.empty() && losses.size() != learners.size()) {
    throw std::invalid_argument("LearnAll: " + std::to_string(losses.size()) + " losses for " +
                                std::to_string(learners.size()) + " learners");
  }
  // Parallelism is over agents only; products inside one agent's step stay single-threaded.
  Eigen::setNbThreads(1);
#ifdef FWUAV_WITH_OPENBLAS
  if (openblas_set_num_threads != nullptr) openblas_set_num_threads(1);
#endif
  const int n = static_cast<int>(learners.size());
  threads = std::max(1, std::min(threads, n));
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    std::optional<float> loss = learners[i]->Learn();
    if (!losses.empty()) losses[i] = loss;
  }
}

}  // namespace fwuav
