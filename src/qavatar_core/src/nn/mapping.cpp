#include "qavatar_core/nn/mapping.hpp"

#include <algorithm>

#include <stdexcept>
#include <string>

#include "qavatar_core/nn/mlp.hpp"

namespace qavatar_core {

namespace {

constexpr double kSlope = 0.2;

std::vector<std::vector<int64_t>> mapping_shapes(int64_t ds, int64_t da, int64_t out) {
  if (ds <= 0 || da <= 0 || out <= 0) throw std::invalid_argument("MappingNetwork: bad sizes");
  const int64_t b = MappingNetwork::kBranchWidth, h = MappingNetwork::kHeadWidth;
  return {{ds, b},    {b}, {b, b}, {b},                    // state branch
          {da, b},    {b}, {b, b}, {b},                    // action branch
          {2 * b, h}, {h}, {h, h}, {h}, {h, out}, {out}};  // head
}

torch::Tensor leaky(const torch::Tensor& x) { return torch::leaky_relu(x, kSlope); }

}  // namespace

MappingNetwork::MappingNetwork(int64_t target_obs_dim, int64_t target_act_dim, int64_t latent_dim,
                               torch::Generator& init_generator)
    : latent_dim_(latent_dim), params_(mapping_shapes(target_obs_dim, target_act_dim, latent_dim)) {
  const auto& p = params_.frozen();
  for (size_t i = 0; i + 1 < p.size(); i += 2) init_linear_uniform(p[i], p[i + 1], init_generator);
}

torch::Tensor MappingNetwork::forward(const torch::Tensor& obs, const torch::Tensor& act,
                                      bool frozen) const {
  const auto& p = frozen ? params_.frozen() : params_.trainable();
  // Each branch ends with its activation; the head's last layer with tanh.
  const torch::Tensor hs = leaky(mlp_forward(obs, layer_slice(p, 0, 2), kSlope));
  const torch::Tensor ha = leaky(mlp_forward(act, layer_slice(p, 2, 2), kSlope));
  return torch::tanh(mlp_forward(torch::cat({hs, ha}, 1), layer_slice(p, 4, 3), kSlope));
}

SourceDecoder SourceDecoder::separate(FittedFlow state, FittedFlow action) {
  SourceDecoder d;
  d.obs_dim_ = state.flow.shape().dim;
  d.act_dim_ = action.flow.shape().dim;
  d.flows_.push_back(std::move(state));
  d.flows_.push_back(std::move(action));
  return d;
}

SourceDecoder SourceDecoder::joint(FittedFlow joint, int64_t obs_dim) {
  SourceDecoder d;
  if (obs_dim <= 0 || obs_dim >= joint.flow.shape().dim)
    throw std::invalid_argument("SourceDecoder::joint: obs_dim " + std::to_string(obs_dim) +
                                " does not split a flow of dim " +
                                std::to_string(joint.flow.shape().dim));
  d.obs_dim_ = obs_dim;
  d.act_dim_ = joint.flow.shape().dim - obs_dim;
  d.flows_.push_back(std::move(joint));
  return d;
}

torch::Tensor SourceDecoder::decode(const torch::Tensor& z) const {
  if (flows_.size() == 1) {
    const FittedFlow& f = flows_[0];
    const torch::Tensor x = f.normalisation.denormalise(f.flow.inverse(z));
    return torch::cat({x.narrow(1, 0, obs_dim_), x.narrow(1, obs_dim_, act_dim_).clamp(-1.0, 1.0)},
                      1);
  }
  const FittedFlow& fs = flows_[0];
  const FittedFlow& fa = flows_[1];
  const torch::Tensor s = fs.normalisation.denormalise(fs.flow.inverse(z.narrow(1, 0, obs_dim_)));
  const torch::Tensor a =
      fa.normalisation.denormalise(fa.flow.inverse(z.narrow(1, obs_dim_, act_dim_)));
  return torch::cat({s, a.clamp(-1.0, 1.0)}, 1);
}

int64_t SourceDecoder::flow_width() const {
  int64_t width = 0;
  for (const FittedFlow& f : flows_) width = std::max(width, f.flow.shape().hidden);
  return width;
}

}  // namespace qavatar_core
