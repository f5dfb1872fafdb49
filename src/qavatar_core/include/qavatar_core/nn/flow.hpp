#pragma once

// RealNVP normalizing flow (Dinh et al. 2017) as QAvatar uses it: a bijection f from (normalised)
// source data x to a latent z whose prior is a "mollified uniform" on the box [-1, 1]^d, so that
// every latent point inside the box maps back (g = f^-1) to a feasible source state or action.
//
// Coupling k with binary mask m_k (1: passed through): with h = x * m,
//   s = tanh(S(h)) * (1 - m),  t = T(h) * (1 - m),  z = h + (1 - m) * (x * exp(s) + t),
//   log|det dz/dx| = sum(s).
// S and T are MLPs d -> hidden -> hidden -> d with LeakyReLU (slope 0.01), evaluated together
// as one stacked pair. Masks alternate between the first and the second half of the dims.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "qavatar_core/nn/torch_api.hpp"

#include "qavatar_core/nn/flat_parameters.hpp"

namespace qavatar_core {

struct FlowShape {
  int64_t dim = 0;
  int64_t couplings = 6;
  int64_t hidden = 256;
};

class RealNvp {
 public:
  RealNvp(FlowShape shape, torch::Generator& init_generator, torch::Dtype dtype = torch::kFloat32);

  // Data -> latent: z [batch, dim] and log|det dz/dx| [batch]. Gradients reach the parameters.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& x) const;
  // Latent -> data. `frozen`: the parameters receive no gradient (the inputs still do), as
  // inside QAvatar's mapping.
  torch::Tensor inverse(const torch::Tensor& z, bool frozen = true) const;

  const FlowShape& shape() const { return shape_; }
  torch::Dtype dtype() const { return params_.flat().scalar_type(); }
  FlatParameters& parameters() { return params_; }
  const FlatParameters& parameters() const { return params_; }

 private:
  // The stacked (S, T) parameters of coupling k.
  std::vector<torch::Tensor> coupling(const std::vector<torch::Tensor>& all, int64_t k) const;

  FlowShape shape_;
  FlatParameters params_;
  std::vector<torch::Tensor> masks_;  // [dim] each, 1 = passed through
};

// log p(z) of the mollified uniform prior: log N(v / sigma; 0, 1), v = summed violation of the
// box [-1, 1]^d per sample (0 inside). z [batch, d] -> [batch].
torch::Tensor mollified_uniform_log_prob(const torch::Tensor& z, double sigma = 1e-4);
// Negative log-likelihood per sample, -(log det + log p(f(x))) [batch].
torch::Tensor flow_nll(const RealNvp& flow, const torch::Tensor& x, double sigma = 1e-4);

// How raw data are normalised before the flow: (x - mean) / (std + 1e-8) for states; actions are
// passed raw (mean 0, std 1, eps 0).
struct FlowNormalisation {
  std::vector<double> mean;
  std::vector<double> std;
  double eps = 0.0;
  static FlowNormalisation of_data(const torch::Tensor& raw);  // z-scores, eps 1e-8
  static FlowNormalisation identity(int64_t dim);
  torch::Tensor normalise(const torch::Tensor& raw) const;
  torch::Tensor denormalise(const torch::Tensor& normalised) const;
};

// The checks the authors logged, on normalised data.
struct FlowValidity {
  double val_nll = 0.0;   // mean NLL of the held-out data
  double recall = 0.0;    // fraction of held-out data that f maps inside the latent box
  double accuracy = 0.0;  // fraction of uniform latent samples that g maps inside the data's
                          // bounding box (the training data's, per dimension)
};
FlowValidity flow_validity(const RealNvp& flow, const torch::Tensor& train,
                           const torch::Tensor& val, int64_t latent_samples,
                           torch::Generator& generator, double sigma = 1e-4);

struct FlowFitConfig {
  double learning_rate = 1e-4;  // the authors: 1e-5 over 5000 epochs (see docs)
  int64_t batch_size = 512;
  double grad_clip_norm = 0.1;
  double val_fraction = 0.05;
  int64_t max_epochs = 2000;
  // true: stop when the validation NLL has not improved by min_delta for `patience` epochs and
  // restore the best epoch's parameters. false (the authors' schedule): run all max_epochs and
  // keep the final parameters.
  bool keep_best = true;
  int64_t patience = 30;
  double min_delta = 1e-3;
  double prior_sigma = 1e-4;
  uint64_t seed = 0;
};

struct FlowEpoch {
  int64_t epoch = 0;
  double train_nll = 0.0;
  double val_nll = 0.0;
  double seconds = 0.0;  // since the fit started
};

struct FlowFitResult {
  std::vector<FlowEpoch> curve;  // every epoch, those of resumed processes included
  int64_t best_epoch = 0;
  FlowValidity validity;  // of the parameters kept (the best epoch's or the final ones)
  int64_t train_size = 0;
  int64_t val_size = 0;
  int64_t skipped_steps = 0;  // batches whose loss or gradient was not finite
  bool stopped = false;       // ended by FlowFitHooks::stop_requested before its schedule did
};

// Everything a fit needs to continue after its last completed epoch exactly as if it had not
// stopped: parameters, Adam's moments, the shuffling generator, the best epoch so far.
struct FlowFitState {
  int64_t epochs_done = 0;
  torch::Tensor params;       // [numel], the flow's dtype
  torch::Tensor best_params;  // [numel], of best_epoch; undefined unless config.keep_best
  torch::Tensor exp_avg, exp_avg_sq;
  int64_t adam_steps = 0;
  torch::Tensor generator_state;  // the CPU generator's, after the split and epochs_done shuffles
  double best_val = 0.0;
  int64_t best_epoch = 0;
  int64_t since_best = 0;
  int64_t skipped_steps = 0;
  std::vector<FlowEpoch> curve;
};

// Optional controls of a long fit. `on_epoch` sees each epoch as it ends; `on_checkpoint`
// receives the state every `checkpoint_every` epochs and when the fit ends or stops;
// `stop_requested` is asked after each epoch (a signal: the fit checkpoints and returns).
// `resume`: continue from a state saved by a fit of the same data, flow and config.
struct FlowFitHooks {
  std::function<void(const FlowEpoch&)> on_epoch;
  std::function<void(const FlowFitState&)> on_checkpoint;
  int64_t checkpoint_every = 0;
  std::function<bool()> stop_requested;
  const FlowFitState* resume = nullptr;
};

// Fits `flow` to normalised data [n, dim] (shuffled, split 95/5), Adam with gradient-norm
// clipping; with config.keep_best, keeps and finally restores the parameters of the best
// validation epoch.
FlowFitResult fit_flow(RealNvp& flow, const torch::Tensor& data, const FlowFitConfig& config,
                       const FlowFitHooks& hooks = {});

// A fit's state as one checkpoint-format file (atomic, checksummed), values in the flow's dtype.
// `data_digest` names the data it was fitted to (tensor_digest); loading refuses, naming the
// file, a state of another flow shape, dtype or data (CheckpointError / ConfigError).
void save_flow_fit_state(const std::string& path, const FlowFitState& state, const RealNvp& flow,
                         const std::string& data_digest);
FlowFitState load_flow_fit_state(const std::string& path, const RealNvp& flow,
                                 const std::string& data_digest);
// A hex digest (CRC-32 of the float64 values, and the shape) that tells data sets apart.
std::string tensor_digest(const torch::Tensor& t);

// A fitted flow with its normalisation, as one checkpoint-format file (atomic, checksummed).
struct FittedFlow {
  RealNvp flow;
  FlowNormalisation normalisation;
};
void save_flow(const std::string& path, const RealNvp& flow, const FlowNormalisation& norm);
// The parameters are stored as float64 whatever the fit used; `dtype` is the loaded flow's.
// CheckpointError for an unreadable file, ConfigError when it is not a flow file.
FittedFlow load_flow(const std::string& path, torch::Dtype dtype = torch::kFloat32);

}  // namespace qavatar_core
