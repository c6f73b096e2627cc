#include "nn/dueling_network.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nn/gemm.h"

namespace fwuav {
namespace {

void CheckPositive(const char* key, int value) {
  if (value <= 0) {
    throw std::invalid_argument(std::string("NetworkShape.") + key + " must be > 0, got " +
                                std::to_string(value));
  }
}

}  // namespace

void NetworkShape::Validate() const {
  CheckPositive("input_size", input_size);
  CheckPositive("num_actions", num_actions);
  for (int v : trunk) CheckPositive("trunk[]", v);
  for (int v : value) CheckPositive("value[]", v);
  for (int v : advantage) CheckPositive("advantage[]", v);
}

template <typename Scalar>
DuelingNetworkT<Scalar>::DuelingNetworkT(const NetworkShape& shape) : shape_(shape) {
  shape_.Validate();
  BuildLayers();
}

template <typename Scalar>
DuelingNetworkT<Scalar>::DuelingNetworkT(const DuelingNetworkT& other)
    : DuelingNetworkT(other.shape_) {
  params_ = other.params_;
  grads_ = other.grads_;
  Reserve(other.forward_capacity_, other.backward_capacity_);
}

template <typename Scalar>
DuelingNetworkT<Scalar>& DuelingNetworkT<Scalar>::operator=(const DuelingNetworkT& other) {
  if (this == &other) return *this;
  if (!(shape_ == other.shape_)) {
    *this = DuelingNetworkT(other);
    return *this;
  }
  std::copy(other.params_.begin(), other.params_.end(), params_.begin());
  std::copy(other.grads_.begin(), other.grads_.end(), grads_.begin());
  last_input_ = nullptr;
  last_batch_ = 0;
  return *this;
}

template <typename Scalar>
void DuelingNetworkT<Scalar>::BuildLayers() {
  layers_.clear();
  std::ptrdiff_t offset = 0;
  auto add = [&](std::string name, int in, int out, bool relu) {
    DenseLayer layer{std::move(name), in, out, relu, offset, offset + std::ptrdiff_t{in} * out};
    offset = layer.bias_offset + out;
    layers_.push_back(std::move(layer));
  };
  int width = shape_.input_size;
  trunk_ = {0, static_cast<int>(shape_.trunk.size())};
  for (std::size_t i = 0; i < shape_.trunk.size(); ++i) {
    add("trunk" + std::to_string(i), width, shape_.trunk[i], true);
    width = shape_.trunk[i];
  }
  const int trunk_width = width;
  auto add_stream = [&](const char* name, const std::vector<int>& hidden, int outputs) {
    Stream stream{static_cast<int>(layers_.size()), static_cast<int>(hidden.size()) + 1};
    int w = trunk_width;
    for (std::size_t i = 0; i < hidden.size(); ++i) {
      add(name + std::to_string(i), w, hidden[i], true);
      w = hidden[i];
    }
    add(name + std::to_string(hidden.size()), w, outputs, shape_.relu_stream_outputs);
    return stream;
  };
  value_ = add_stream("value", shape_.value, 1);
  advantage_ = add_stream("advantage", shape_.advantage, shape_.num_actions);

  act_offset_.clear();
  act_rows_ = 0;
  for (const DenseLayer& layer : layers_) {
    act_offset_.push_back(act_rows_);
    act_rows_ += layer.out;
  }
  params_.assign(offset, Scalar(0));
  grads_.assign(offset, Scalar(0));
  act_.clear();
  dz_.clear();
  q_.clear();
  forward_capacity_ = backward_capacity_ = 0;
  last_input_ = nullptr;
  last_batch_ = 0;
}

template <typename Scalar>
void DuelingNetworkT<Scalar>::Initialize(Rng& rng) {
  for (const DenseLayer& layer : layers_) {
    const double limit =
        layer.relu ? std::sqrt(6.0 / layer.in) : std::sqrt(6.0 / (layer.in + layer.out));
    Scalar* w = params_.data() + layer.weight_offset;
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t{layer.in} * layer.out; ++i) {
      w[i] = static_cast<Scalar>((2.0 * Uniform01(rng) - 1.0) * limit);
    }
    std::fill_n(params_.data() + layer.bias_offset, layer.out, Scalar(0));
  }
}

template <typename Scalar>
void DuelingNetworkT<Scalar>::Reserve(int max_forward_batch, int max_backward_batch) {
  if (max_forward_batch > forward_capacity_) {
    forward_capacity_ = max_forward_batch;
    act_.assign(act_rows_ * forward_capacity_, Scalar(0));
    q_.assign(std::size_t{static_cast<std::size_t>(shape_.num_actions)} * forward_capacity_,
              Scalar(0));
    last_input_ = nullptr;  // activations are gone
    last_batch_ = 0;
  }
  if (max_backward_batch > backward_capacity_) {
    backward_capacity_ = max_backward_batch;
    dz_.assign(act_rows_ * backward_capacity_, Scalar(0));
  }
}

template <typename Scalar>
const Scalar* DuelingNetworkT<Scalar>::Forward(const Scalar* input, int batch) {
  if (batch <= 0) throw std::invalid_argument("DuelingNetwork::Forward: batch must be > 0");
  Reserve(batch, 0);
  const Scalar* p = params_.data();
  auto run = [&](int l, const Scalar* x) {
    const DenseLayer& layer = layers_[l];
    MatMulBiasAct<Scalar>(layer.out, batch, layer.in, p + layer.weight_offset, layer.out, x,
                          layer.in, p + layer.bias_offset, layer.relu, Activation(l), layer.out);
    return static_cast<const Scalar*>(Activation(l));
  };
  const Scalar* x = input;
  for (int l = trunk_.first; l < trunk_.first + trunk_.count; ++l) x = run(l, x);
  const Scalar* trunk_out = x;
  for (const Stream* s : {&value_, &advantage_}) {
    x = trunk_out;
    for (int l = s->first; l < s->first + s->count; ++l) x = run(l, x);
  }
  // Q(a, j) = V(j) + A(a, j) - mean_a' A(a', j), per sample j.
  const int na = shape_.num_actions;
  const Scalar* v = Activation(value_.first + value_.count - 1);
  const Scalar* a = Activation(advantage_.first + advantage_.count - 1);
  Scalar* q = q_.data();
  for (int j = 0; j < batch; ++j) {
    const Scalar* aj = a + std::ptrdiff_t{j} * na;
    Scalar sum = 0;
    for (int i = 0; i < na; ++i) sum += aj[i];
    const Scalar shift = v[j] - sum / static_cast<Scalar>(na);
    for (int i = 0; i < na; ++i) q[std::ptrdiff_t{j} * na + i] = aj[i] + shift;
  }
  last_input_ = input;
  last_batch_ = batch;
  return q_.data();
}

template <typename Scalar>
const Scalar* DuelingNetworkT<Scalar>::last_value() const {
  return Activation(value_.first + value_.count - 1);
}

template <typename Scalar>
const Scalar* DuelingNetworkT<Scalar>::last_advantage() const {
  return Activation(advantage_.first + advantage_.count - 1);
}

template <typename Scalar>
void DuelingNetworkT<Scalar>::Backward(const Scalar* dloss_dq, int batch,
                                       bool accumulate_gradients) {
  if (last_input_ == nullptr || batch <= 0 || batch > last_batch_) {
    throw std::invalid_argument("DuelingNetwork::Backward: batch " + std::to_string(batch) +
                                " not covered by the last Forward (" + std::to_string(last_batch_) +
                                ")");
  }
  Reserve(0, batch);
  const int na = shape_.num_actions;
  const int v_out = value_.first + value_.count - 1;
  const int a_out = advantage_.first + advantage_.count - 1;
  // dL/dV(j) = Σ_a dL/dQ(a, j);  dL/dA(a, j) = dL/dQ(a, j) - mean_a' dL/dQ(a', j).
  Scalar* dv = Delta(v_out);
  Scalar* da = Delta(a_out);
  const Scalar* v = Activation(v_out);
  const Scalar* a = Activation(a_out);
  for (int j = 0; j < batch; ++j) {
    const Scalar* g = dloss_dq + std::ptrdiff_t{j} * na;
    Scalar sum = 0;
    for (int i = 0; i < na; ++i) sum += g[i];
    const Scalar mean = sum / static_cast<Scalar>(na);
    dv[j] = sum;
    for (int i = 0; i < na; ++i) da[std::ptrdiff_t{j} * na + i] = g[i] - mean;
    if (shape_.relu_stream_outputs) {
      if (!(v[j] > 0)) dv[j] = 0;
      for (int i = 0; i < na; ++i) {
        if (!(a[std::ptrdiff_t{j} * na + i] > 0)) da[std::ptrdiff_t{j} * na + i] = 0;
      }
    }
  }
  BackwardStream(value_, batch, /*accumulate_into_trunk=*/false, accumulate_gradients);
  BackwardStream(advantage_, batch, /*accumulate_into_trunk=*/true, accumulate_gradients);
  BackwardStream(trunk_, batch, false, accumulate_gradients);
}

// Back-propagates the deltas of a stream's last layer (already in Delta()) through the stream:
// weight and bias gradients of each layer and the deltas of the layer below. A stream's first
// layer writes (value) or adds (advantage) its input delta into the trunk's last layer; the
// trunk's first layer needs no input delta.
template <typename Scalar>
void DuelingNetworkT<Scalar>::BackwardStream(const Stream& stream, int batch,
                                             bool accumulate_into_trunk,
                                             bool accumulate_gradients) {
  const bool is_trunk = (&stream == &trunk_);
  const int trunk_last = trunk_.count > 0 ? trunk_.first + trunk_.count - 1 : -1;
  for (int l = stream.first + stream.count - 1; l >= stream.first; --l) {
    const DenseLayer& layer = layers_[l];
    // The layer's input: the previous layer in the stream, the trunk output, or the network input.
    int below = -1;
    if (l > stream.first) {
      below = l - 1;
    } else if (!is_trunk) {
      below = trunk_last;
    }
    const Scalar* x = below >= 0 ? Activation(below) : last_input_;
    const Scalar* dz = Delta(l);
    // dW = dZ · Xᵀ,  db = Σ_j dZ(:, j).
    MatMulTransB<Scalar>(layer.out, layer.in, batch, dz, layer.out, x, layer.in,
                         grads_.data() + layer.weight_offset, layer.out, accumulate_gradients);
    // Summed column after column in a fixed order (vectorised over rows), so that the result does
    // not depend on the buffers' alignment, as Eigen's partial reductions can.
    Scalar* db = grads_.data() + layer.bias_offset;
    if (!accumulate_gradients) std::fill_n(db, layer.out, Scalar(0));
    for (int j = 0; j < batch; ++j) {
      const Scalar* col = dz + std::ptrdiff_t{j} * layer.out;
      for (int i = 0; i < layer.out; ++i) db[i] += col[i];
    }
    if (below < 0) continue;
    // dZ_below = (Wᵀ dZ) ⊙ [X > 0]  (X is the ReLU output of the layer below).
    const bool accumulate = (l == stream.first) && accumulate_into_trunk;
    MatMulTransAMasked<Scalar>(layer.in, batch, layer.out, params_.data() + layer.weight_offset,
                               layer.out, dz, layer.out, x, layer.in, accumulate, Delta(below),
                               layer.in);
  }
}

template class DuelingNetworkT<float>;
template class DuelingNetworkT<double>;

}  // namespace fwuav
