#pragma once

// A network's parameters as views into ONE flat float32 buffer, with gradients in a second
// flat buffer. Optimisers (Adam), Polyak averaging, copies and checkpoints then work on one
// contiguous tensor instead of looping over parameters (one kernel instead of ~10 per tensor).
#include <cstdint>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/io/state_list.hpp"

namespace qavatar_core {

class FlatParameters {
 public:
  FlatParameters() = default;
  // One parameter per shape, laid out in order in the flat buffer; zero-initialised. float32
  // unless asked (the flow fit's float64 comparison).
  explicit FlatParameters(const std::vector<std::vector<int64_t>>& shapes,
                          torch::Dtype dtype = torch::kFloat32);

  // [numel] (float32 unless constructed otherwise): the values; parameters alias it. Mutate
  // only under NoGradGuard.
  const torch::Tensor& flat() const { return flat_; }
  // [numel] float32: gradients; every trainable parameter's .grad() aliases it, so autograd
  // accumulates into it in place.
  const torch::Tensor& flat_grad() const { return flat_grad_; }
  // Leaves with requires_grad = true (for the parameter's own loss).
  const std::vector<torch::Tensor>& trainable() const { return trainable_; }
  // The same storage with requires_grad = false: gradients flow through these to the
  // inputs but not into the parameters (e.g. the critic inside the actor loss).
  const std::vector<torch::Tensor>& frozen() const { return frozen_; }
  const std::vector<std::vector<int64_t>>& shapes() const { return shapes_; }
  int64_t numel() const { return flat_.defined() ? flat_.numel() : 0; }

  void zero_grad();
  // Copies values (not gradients) from another store with identical shapes.
  void copy_from(const FlatParameters& other);

  FlatParameters(const FlatParameters&) = delete;
  FlatParameters& operator=(const FlatParameters&) = delete;
  FlatParameters(FlatParameters&&) = default;
  FlatParameters& operator=(FlatParameters&&) = default;

 private:
  std::vector<std::vector<int64_t>> shapes_;
  torch::Tensor flat_;       // [numel] float32
  torch::Tensor flat_grad_;  // [numel] float32
  std::vector<torch::Tensor> trainable_;
  std::vector<torch::Tensor> frozen_;
};

// Adam (Kingma & Ba; torch.optim.Adam without amsgrad, same arithmetic) on a FlatParameters:
// three fused passes over the flat buffers per step. weight_decay > 0 makes it AdamW
// (torch.optim.AdamW: decoupled decay, p *= 1 - lr * weight_decay before the Adam step).
class FlatAdam {
 public:
  struct Options {
    double lr = 3e-4;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double eps = 1e-8;
    double weight_decay = 0.0;  // decoupled (AdamW)
  };
  FlatAdam() = default;
  FlatAdam(FlatParameters* params, Options options);

  // Applies one step with the gradients currently in params->flat_grad().
  void step();
  int64_t steps() const { return step_; }
  const Options& options() const { return options_; }
  const torch::Tensor& exp_avg() const { return exp_avg_; }        // [numel] float32
  const torch::Tensor& exp_avg_sq() const { return exp_avg_sq_; }  // [numel] float32
  // For checkpoints: restores moment estimates and the step count.
  void set_state(const torch::Tensor& exp_avg, const torch::Tensor& exp_avg_sq, int64_t step);

 private:
  FlatParameters* params_ = nullptr;
  Options options_;
  torch::Tensor exp_avg_;     // [numel] float32
  torch::Tensor exp_avg_sq_;  // [numel] float32
  torch::Tensor denom_;       // [numel] float32, scratch
  int64_t step_ = 0;
};

// A checkpoint section of a FlatAdam's step count and moment estimates.
void add_adam_state(StateList& list, std::string section, FlatAdam* optimiser);

}  // namespace qavatar_core
