#include "qavatar_core/inference/eigen_actor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace qavatar_core {

namespace {
// As nn/tanh_gaussian_actor.hpp clamps the log-std.
constexpr float kLogStdMin = -20.0f;
constexpr float kLogStdMax = 2.0f;
}  // namespace

EigenActor::EigenActor(const ActorWeights& w) : obs_dim_(w.obs_dim), act_dim_(w.act_dim) {
  if (w.obs_dim <= 0 || w.act_dim <= 0) {
    throw std::invalid_argument("actor weights: obs_dim " + std::to_string(w.obs_dim) +
                                " and act_dim " + std::to_string(w.act_dim) + " must be positive");
  }
  if (w.layers.empty()) throw std::invalid_argument("actor weights: no layers");
  int64_t in = w.obs_dim;
  for (size_t l = 0; l < w.layers.size(); ++l) {
    const DenseLayer& layer = w.layers[l];
    const std::string name = "actor weights: layer " + std::to_string(l) + " ";
    if (layer.in != in) {
      throw std::invalid_argument(name + "takes " + std::to_string(layer.in) +
                                  " inputs, expected " + std::to_string(in));
    }
    if (layer.out <= 0) throw std::invalid_argument(name + "has no outputs");
    if (layer.weight.size() != static_cast<size_t>(layer.in * layer.out) ||
        layer.bias.size() != static_cast<size_t>(layer.out)) {
      throw std::invalid_argument(name + "holds " + std::to_string(layer.weight.size()) +
                                  " weights and " + std::to_string(layer.bias.size()) +
                                  " biases for a " + std::to_string(layer.out) + "x" +
                                  std::to_string(layer.in) + " layer");
    }
    weights_.emplace_back(Eigen::Map<const RowMajor>(layer.weight.data(), layer.out, layer.in));
    biases_.emplace_back(Eigen::Map<const Eigen::VectorXf>(layer.bias.data(), layer.out));
    buffers_.emplace_back(Eigen::VectorXf::Zero(layer.out));
    in = layer.out;
  }
  if (in != 2 * w.act_dim) {
    throw std::invalid_argument(
        "actor weights: the last layer gives " + std::to_string(in) +
        " outputs, expected 2 * act_dim = " + std::to_string(2 * w.act_dim));
  }
}

void EigenActor::forward(const float* obs) {
  const Eigen::Map<const Eigen::VectorXf> x(obs, obs_dim_);
  for (size_t l = 0; l < weights_.size(); ++l) {
    Eigen::VectorXf& y = buffers_[l];
    if (l == 0) {
      y.noalias() = weights_[l] * x;
    } else {
      y.noalias() = weights_[l] * buffers_[l - 1];
    }
    y += biases_[l];
    if (l + 1 < weights_.size()) y = y.cwiseMax(0.0f);  // ReLU between layers
  }
}

void EigenActor::deterministic(const float* obs, float* action) {
  forward(obs);
  const Eigen::VectorXf& out = buffers_.back();
  for (int64_t i = 0; i < act_dim_; ++i) action[i] = std::tanh(out[i]);
}

void EigenActor::sample(const float* obs, const float* noise, float* action) {
  forward(obs);
  const Eigen::VectorXf& out = buffers_.back();
  for (int64_t i = 0; i < act_dim_; ++i) {
    const float log_std = std::clamp(out[act_dim_ + i], kLogStdMin, kLogStdMax);
    action[i] = std::tanh(out[i] + std::exp(log_std) * noise[i]);
  }
}

}  // namespace qavatar_core
