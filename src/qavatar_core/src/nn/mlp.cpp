#include "qavatar_core/nn/mlp.hpp"

#include <cmath>
#include <stdexcept>

namespace qavatar_core {

std::vector<std::vector<int64_t>> mlp_parameter_shapes(const MlpSizes& sizes, int64_t members) {
  if (sizes.in <= 0 || sizes.out <= 0) throw std::invalid_argument("MLP sizes must be positive");
  for (int64_t h : sizes.hidden) {
    if (h <= 0) throw std::invalid_argument("MLP hidden sizes must be positive");
  }
  std::vector<std::vector<int64_t>> shapes;
  for (int64_t l = 0; l < sizes.layers(); ++l) {
    const int64_t in = sizes.in_of(l), out = sizes.out_of(l);
    if (members == 0) {
      shapes.push_back({in, out});
      shapes.push_back({out});
    } else {
      shapes.push_back({members, in, out});
      shapes.push_back({members, 1, out});
    }
  }
  return shapes;
}

void init_linear_uniform(torch::Tensor weight, torch::Tensor bias, torch::Generator& generator) {
  torch::NoGradGuard no_grad;
  const double bound = 1.0 / std::sqrt(static_cast<double>(weight.size(-2)));
  weight.uniform_(-bound, bound, generator);
  bias.uniform_(-bound, bound, generator);
}

void init_mlp_uniform(const FlatParameters& params, const MlpSizes& sizes,
                      torch::Generator& generator) {
  const auto& p = params.frozen();
  for (int64_t l = 0; l < sizes.layers(); ++l)
    init_linear_uniform(p[2 * l], p[2 * l + 1], generator);
}

namespace {

torch::Tensor activate(const torch::Tensor& h, double negative_slope) {
  return negative_slope > 0 ? torch::leaky_relu(h, negative_slope) : torch::relu(h);
}

}  // namespace

torch::Tensor mlp_forward(const torch::Tensor& x, const std::vector<torch::Tensor>& params,
                          double negative_slope) {
  const size_t layers = params.size() / 2;
  torch::Tensor h = x;
  for (size_t l = 0; l < layers; ++l) {
    h = torch::addmm(params[2 * l + 1], h, params[2 * l]);
    if (l + 1 < layers) h = activate(h, negative_slope);
  }
  return h;
}

torch::Tensor stacked_mlp_forward(const torch::Tensor& x, const std::vector<torch::Tensor>& params,
                                  double negative_slope) {
  const size_t layers = params.size() / 2;
  const int64_t members = params[0].size(0);
  torch::Tensor h = x.dim() == 2 ? x.unsqueeze(0).expand({members, x.size(0), x.size(1)}) : x;
  for (size_t l = 0; l < layers; ++l) {
    h = torch::baddbmm(params[2 * l + 1], h, params[2 * l]);
    if (l + 1 < layers) h = activate(h, negative_slope);
  }
  return h;
}

std::vector<torch::Tensor> layer_slice(const std::vector<torch::Tensor>& params, size_t first,
                                       size_t count) {
  if (2 * (first + count) > params.size())
    throw std::out_of_range("layer_slice: not that many layers");
  return {params.begin() + static_cast<std::ptrdiff_t>(2 * first),
          params.begin() + static_cast<std::ptrdiff_t>(2 * (first + count))};
}

Mlp::Mlp(MlpSizes sizes, int64_t members, torch::Generator& generator)
    : sizes_(std::move(sizes)), members_(members), params_(mlp_parameter_shapes(sizes_, members)) {
  init_mlp_uniform(params_, sizes_, generator);
}

torch::Tensor Mlp::forward(const torch::Tensor& x) const {
  return members_ == 0 ? mlp_forward(x, params_.trainable())
                       : stacked_mlp_forward(x, params_.trainable());
}

torch::Tensor Mlp::forward_frozen(const torch::Tensor& x) const {
  return members_ == 0 ? mlp_forward(x, params_.frozen())
                       : stacked_mlp_forward(x, params_.frozen());
}

}  // namespace qavatar_core
