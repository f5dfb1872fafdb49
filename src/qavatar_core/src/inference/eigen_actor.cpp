#include "qavatar_core/inference/eigen_actor.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace qavatar_core {

namespace {
// As nn/tanh_gaussian_actor.hpp clamps the log-std.
constexpr float kLogStdMin = -20.0f;
constexpr float kLogStdMax = 2.0f;
}  // namespace

struct EigenActor::Network {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<RowMajor> weights;         // [out, in]
  std::vector<Eigen::VectorXf> biases;   // [out]
  std::vector<Eigen::VectorXf> buffers;  // one per layer output

  // Runs the network on obs [in]; the output (mean, then log-std) is in buffers.back().
  void forward(const float* obs, int64_t in) {
    const Eigen::Map<const Eigen::VectorXf> x(obs, in);
    for (size_t l = 0; l < weights.size(); ++l) {
      Eigen::VectorXf& y = buffers[l];
      if (l == 0) {
        y.noalias() = weights[l] * x;
      } else {
        y.noalias() = weights[l] * buffers[l - 1];
      }
      y += biases[l];
      if (l + 1 < weights.size()) y = y.cwiseMax(0.0f);  // ReLU between layers
    }
  }
};

EigenActor::~EigenActor() = default;
EigenActor::EigenActor(EigenActor&&) noexcept = default;
EigenActor& EigenActor::operator=(EigenActor&&) noexcept = default;

EigenActor::EigenActor(const ActorWeights& w)
    : obs_dim_(w.obs_dim), act_dim_(w.act_dim), net_(std::make_unique<Network>()) {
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
    net_->weights.emplace_back(
        Eigen::Map<const Network::RowMajor>(layer.weight.data(), layer.out, layer.in));
    net_->biases.emplace_back(Eigen::Map<const Eigen::VectorXf>(layer.bias.data(), layer.out));
    net_->buffers.emplace_back(Eigen::VectorXf::Zero(layer.out));
    in = layer.out;
  }
  if (in != 2 * w.act_dim) {
    throw std::invalid_argument(
        "actor weights: the last layer gives " + std::to_string(in) +
        " outputs, expected 2 * act_dim = " + std::to_string(2 * w.act_dim));
  }
}

void EigenActor::deterministic(const float* obs, float* action) {
  net_->forward(obs, obs_dim_);
  const Eigen::VectorXf& out = net_->buffers.back();
  for (int64_t i = 0; i < act_dim_; ++i) action[i] = std::tanh(out[i]);
}

void EigenActor::sample(const float* obs, const float* noise, float* action) {
  net_->forward(obs, obs_dim_);
  const Eigen::VectorXf& out = net_->buffers.back();
  for (int64_t i = 0; i < act_dim_; ++i) {
    const float log_std = std::clamp(out[act_dim_ + i], kLogStdMin, kLogStdMax);
    action[i] = std::tanh(out[i] + std::exp(log_std) * noise[i]);
  }
}

}  // namespace qavatar_core
