#include <cmath>

#include "qavatar_core/nn/tanh_gaussian_actor.hpp"
#include "qavatar_core/nn/twin_critic.hpp"

namespace qavatar_core {

namespace {

const double kHalfLog2Pi = 0.5 * std::log(2.0 * M_PI);
const double kLog2 = std::log(2.0);

// The tanh correction per dimension. [batch, act_dim]
torch::Tensor tanh_correction(const torch::Tensor& u, TanhCorrection correction) {
  if (correction == TanhCorrection::kSb3) {
    const torch::Tensor a = torch::tanh(u);
    return torch::log(1.0 - a * a + 1e-6);
  }
  return 2.0 * (kLog2 - u - torch::softplus(-2.0 * u));
}

}  // namespace

torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                     const torch::Tensor& log_std, TanhCorrection correction) {
  const torch::Tensor z = (u - mean) * torch::exp(-log_std);
  const torch::Tensor per_dim =
      -0.5 * z * z - log_std - kHalfLog2Pi - tanh_correction(u, correction);
  return per_dim.sum(1);
}

TanhGaussianActor::TanhGaussianActor(int64_t obs_dim, int64_t act_dim,
                                     const std::vector<int64_t>& hidden,
                                     torch::Generator& init_generator, TanhCorrection correction)
    : obs_dim_(obs_dim),
      act_dim_(act_dim),
      correction_(correction),
      net_(MlpSizes{obs_dim, hidden, 2 * act_dim}, 0, init_generator) {}

std::pair<torch::Tensor, torch::Tensor> TanhGaussianActor::distribution(
    const torch::Tensor& obs) const {
  const torch::Tensor out = net_.forward(obs);  // [batch, 2 * act_dim]
  return {out.narrow(1, 0, act_dim_),
          out.narrow(1, act_dim_, act_dim_).clamp(kLogStdMin, kLogStdMax)};
}

ActorSample TanhGaussianActor::sample(const torch::Tensor& obs, torch::Generator& generator) const {
  return sample(obs, noise(obs.size(0), generator));
}

torch::Tensor TanhGaussianActor::noise(int64_t rows, torch::Generator& generator) const {
  return at::normal(0.0, 1.0, {rows, act_dim_}, generator, torch::dtype(torch::kFloat32));
}

ActorSample TanhGaussianActor::sample(const torch::Tensor& obs, const torch::Tensor& eps) const {
  auto [mean, log_std] = distribution(obs);
  const torch::Tensor u = torch::addcmul(mean, torch::exp(log_std), eps);
  // (u - mean) / std == eps exactly in the reparameterisation, so the Gaussian term needs
  // neither a division nor a gradient path through u.
  const torch::Tensor per_dim =
      (-0.5 * eps * eps - kHalfLog2Pi) - log_std - tanh_correction(u, correction_);
  return {torch::tanh(u), per_dim.sum(1)};
}

torch::Tensor TanhGaussianActor::deterministic(const torch::Tensor& obs) const {
  return deterministic(obs, net_.parameters().trainable(), act_dim_);
}

torch::Tensor TanhGaussianActor::deterministic(const torch::Tensor& obs,
                                               const std::vector<torch::Tensor>& weights,
                                               int64_t act_dim) {
  return torch::tanh(mlp_forward(obs, weights).narrow(1, 0, act_dim));
}

TwinCritic::TwinCritic(int64_t obs_dim, int64_t act_dim, const std::vector<int64_t>& hidden,
                       torch::Generator& init_generator)
    : obs_dim_(obs_dim),
      act_dim_(act_dim),
      online_(MlpSizes{obs_dim + act_dim, hidden, 1}, kMembers, init_generator),
      target_(online_.parameters().shapes()) {
  target_.copy_from(online_.parameters());
}

torch::Tensor TwinCritic::q(const torch::Tensor& obs_act) const {
  return stacked_mlp_forward(obs_act, online_.parameters().trainable()).squeeze(2);
}

torch::Tensor TwinCritic::q_frozen(const torch::Tensor& obs_act) const {
  return stacked_mlp_forward(obs_act, online_.parameters().frozen()).squeeze(2);
}

torch::Tensor TwinCritic::q_target(const torch::Tensor& obs_act) const {
  return stacked_mlp_forward(obs_act, target_.frozen()).squeeze(2);
}

torch::Tensor TwinCritic::q(const torch::Tensor& obs, const torch::Tensor& act) const {
  return q(torch::cat({obs, act}, 1));
}

void TwinCritic::soft_update(double tau) {
  torch::NoGradGuard no_grad;
  torch::Tensor target = target_.flat();
  target.mul_(1.0 - tau).add_(online_.parameters().flat(), tau);
}

}  // namespace qavatar_core
