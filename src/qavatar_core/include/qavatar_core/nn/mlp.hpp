#pragma once

// Multi-layer perceptrons on FlatParameters: ReLU (or a leaky ReLU) after every hidden layer,
// linear output.
// Weights are stored [in, out] so a layer is one addmm (x @ W + b) with no transpose.
// An ensemble of K same-shaped MLPs ("stacked") stores weights [K, in, out] and biases
// [K, 1, out] and evaluates all members with one batched matmul (baddbmm) per layer.
#include <cstdint>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/nn/flat_parameters.hpp"

namespace qavatar_core {

struct MlpSizes {
  int64_t in = 0;
  std::vector<int64_t> hidden;  // e.g. {256, 256}
  int64_t out = 0;
  int64_t layers() const { return static_cast<int64_t>(hidden.size()) + 1; }
  int64_t in_of(int64_t layer) const { return layer == 0 ? in : hidden[layer - 1]; }
  int64_t out_of(int64_t layer) const { return layer + 1 == layers() ? out : hidden[layer]; }
};

// Shapes in FlatParameters order (W0, b0, W1, b1, ...). members == 0: W [in, out], b [out];
// members == K >= 1: W [K, in, out], b [K, 1, out].
std::vector<std::vector<int64_t>> mlp_parameter_shapes(const MlpSizes& sizes, int64_t members);

// torch.nn.Linear's default initialisation: weight and bias ~ U(-1/sqrt(in), 1/sqrt(in)).
// One layer: weight [in, out] or [K, in, out] (in = weight.size(-2)).
void init_linear_uniform(torch::Tensor weight, torch::Tensor bias, torch::Generator& generator);
void init_mlp_uniform(const FlatParameters& params, const MlpSizes& sizes,
                      torch::Generator& generator);

// x [batch, in] -> [batch, out]. negative_slope 0: ReLU; > 0: LeakyReLU with that slope.
torch::Tensor mlp_forward(const torch::Tensor& x, const std::vector<torch::Tensor>& params,
                          double negative_slope = 0.0);
// x [batch, in] (shared by all members) or [K, batch, in] -> [K, batch, out].
torch::Tensor stacked_mlp_forward(const torch::Tensor& x, const std::vector<torch::Tensor>& params,
                                  double negative_slope = 0.0);
// The parameters of layers [first, first + count) of a parameter list (W, b pairs).
std::vector<torch::Tensor> layer_slice(const std::vector<torch::Tensor>& params, size_t first,
                                       size_t count);

// An MLP (or a stack of `members` MLPs) that owns its parameters.
class Mlp {
 public:
  Mlp(MlpSizes sizes, int64_t members, torch::Generator& generator);

  // [batch, in] -> [batch, out] (members == 0) or [K, batch, out]; gradients reach the
  // parameters.
  torch::Tensor forward(const torch::Tensor& x) const;
  // As forward, but the parameters receive no gradient (inputs still do).
  torch::Tensor forward_frozen(const torch::Tensor& x) const;

  const MlpSizes& sizes() const { return sizes_; }
  int64_t members() const { return members_; }
  FlatParameters& parameters() { return params_; }
  const FlatParameters& parameters() const { return params_; }

 private:
  MlpSizes sizes_;
  int64_t members_;
  FlatParameters params_;
};

}  // namespace qavatar_core
