#include "qavatar_core/nn/flow.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/io/state_list.hpp"
#include "qavatar_core/nn/mlp.hpp"
#include "qavatar_msgs/errors.hpp"

namespace qavatar_core {

namespace {

constexpr double kFlowSlope = 0.01;       // torch.nn.LeakyReLU's default
constexpr size_t kLayersPerCoupling = 3;  // d -> hidden -> hidden -> d
constexpr double kHalfLog2Pi = 0.91893853320467274178;

std::vector<std::vector<int64_t>> flow_parameter_shapes(const FlowShape& s) {
  if (s.dim < 2) throw std::invalid_argument("RealNvp: dim must be >= 2 (a coupling splits it)");
  if (s.couplings < 1 || s.hidden < 1) throw std::invalid_argument("RealNvp: bad shape");
  std::vector<std::vector<int64_t>> shapes;
  const int64_t in[] = {s.dim, s.hidden, s.hidden}, out[] = {s.hidden, s.hidden, s.dim};
  for (int64_t k = 0; k < s.couplings; ++k) {
    for (size_t l = 0; l < kLayersPerCoupling; ++l) {
      shapes.push_back({2, in[l], out[l]});  // member 0: S, member 1: T
      shapes.push_back({2, 1, out[l]});
    }
  }
  return shapes;
}

}  // namespace

RealNvp::RealNvp(FlowShape shape, torch::Generator& init_generator, torch::Dtype dtype)
    : shape_(shape), params_(flow_parameter_shapes(shape), dtype) {
  const auto& p = params_.frozen();
  for (size_t i = 0; i + 1 < p.size(); i += 2) init_linear_uniform(p[i], p[i + 1], init_generator);
  const int64_t half = shape_.dim / 2;
  for (int64_t k = 0; k < shape_.couplings; ++k) {
    torch::Tensor m = torch::zeros({shape_.dim}, dtype);
    if (k % 2 == 0) {
      m.narrow(0, 0, half).fill_(1.0);
    } else {
      m.narrow(0, half, shape_.dim - half).fill_(1.0);
    }
    masks_.push_back(m);
  }
}

std::vector<torch::Tensor> RealNvp::coupling(const std::vector<torch::Tensor>& all,
                                             int64_t k) const {
  return layer_slice(all, static_cast<size_t>(k) * kLayersPerCoupling, kLayersPerCoupling);
}

std::pair<torch::Tensor, torch::Tensor> RealNvp::forward(const torch::Tensor& x) const {
  torch::Tensor z = x;
  torch::Tensor log_det = torch::zeros({x.size(0)}, x.options());
  for (int64_t k = 0; k < shape_.couplings; ++k) {
    const torch::Tensor& m = masks_[k];
    const torch::Tensor keep = 1.0 - m;
    const torch::Tensor h = z * m;
    const torch::Tensor st = stacked_mlp_forward(h, coupling(params_.trainable(), k), kFlowSlope);
    const torch::Tensor s = torch::tanh(st[0]) * keep;
    const torch::Tensor t = st[1] * keep;
    z = h + keep * (z * torch::exp(s) + t);
    log_det = log_det + s.sum(1);
  }
  return {z, log_det};
}

torch::Tensor RealNvp::inverse(const torch::Tensor& z, bool frozen) const {
  const auto& all = frozen ? params_.frozen() : params_.trainable();
  torch::Tensor x = z;
  for (int64_t k = shape_.couplings - 1; k >= 0; --k) {
    const torch::Tensor& m = masks_[k];
    const torch::Tensor keep = 1.0 - m;
    const torch::Tensor h = x * m;
    const torch::Tensor st = stacked_mlp_forward(h, coupling(all, k), kFlowSlope);
    const torch::Tensor s = torch::tanh(st[0]) * keep;
    const torch::Tensor t = st[1] * keep;
    x = h + keep * ((x - t) * torch::exp(-s));
  }
  return x;
}

torch::Tensor mollified_uniform_log_prob(const torch::Tensor& z, double sigma) {
  const torch::Tensor v = torch::relu(z.abs() - 1.0).sum(1) / sigma;
  return -0.5 * v.square() - kHalfLog2Pi;
}

torch::Tensor flow_nll(const RealNvp& flow, const torch::Tensor& x, double sigma) {
  auto [z, log_det] = flow.forward(x);
  return -(log_det + mollified_uniform_log_prob(z, sigma));
}

FlowNormalisation FlowNormalisation::of_data(const torch::Tensor& raw) {
  const torch::Tensor d = raw.to(torch::kFloat64);
  const torch::Tensor mean = d.mean(0);
  const torch::Tensor std = d.std(0, /*unbiased=*/false);
  FlowNormalisation n;
  n.mean.assign(mean.data_ptr<double>(), mean.data_ptr<double>() + mean.numel());
  n.std.assign(std.data_ptr<double>(), std.data_ptr<double>() + std.numel());
  n.eps = 1e-8;
  return n;
}

FlowNormalisation FlowNormalisation::identity(int64_t dim) {
  FlowNormalisation n;
  n.mean.assign(static_cast<size_t>(dim), 0.0);
  n.std.assign(static_cast<size_t>(dim), 1.0);
  return n;
}

namespace {
torch::Tensor row_of(const std::vector<double>& v, const torch::Tensor& like) {
  return torch::tensor(v, torch::kFloat64).to(like.scalar_type());
}
}  // namespace

torch::Tensor FlowNormalisation::normalise(const torch::Tensor& raw) const {
  return (raw - row_of(mean, raw)) / (row_of(std, raw) + eps);
}

torch::Tensor FlowNormalisation::denormalise(const torch::Tensor& normalised) const {
  return normalised * (row_of(std, normalised) + eps) + row_of(mean, normalised);
}

FlowValidity flow_validity(const RealNvp& flow, const torch::Tensor& train,
                           const torch::Tensor& val, int64_t latent_samples,
                           torch::Generator& generator, double sigma) {
  torch::NoGradGuard no_grad;
  FlowValidity v;
  auto [z, log_det] = flow.forward(val);
  v.val_nll = (-(log_det + mollified_uniform_log_prob(z, sigma))).mean().item<double>();
  v.recall = (z.abs() <= 1.0).all(1).to(torch::kFloat64).mean().item<double>();
  const torch::Tensor lo = std::get<0>(train.min(0)), hi = std::get<0>(train.max(0));
  const torch::Tensor u = torch::rand({latent_samples, flow.shape().dim}, generator,
                                      torch::TensorOptions().dtype(train.scalar_type())) *
                              2.0 -
                          1.0;
  const torch::Tensor x = flow.inverse(u);
  v.accuracy = ((x >= lo) & (x <= hi)).all(1).to(torch::kFloat64).mean().item<double>();
  return v;
}

namespace {

// One pass over the training data in the generator's order; the epoch's mean training NLL.
double train_epoch(RealNvp& flow, FlatAdam& adam, const torch::Tensor& train,
                   const FlowFitConfig& config, torch::Generator& gen, int64_t& skipped) {
  const int64_t n_train = train.size(0);
  const torch::Tensor order = torch::randperm(n_train, gen);
  double sum = 0.0;
  int64_t batches = 0;
  for (int64_t b = 0; b < n_train; b += config.batch_size) {
    const torch::Tensor idx = order.narrow(0, b, std::min(config.batch_size, n_train - b));
    const torch::Tensor loss =
        flow_nll(flow, train.index_select(0, idx), config.prior_sigma).mean();
    const double value = loss.item<double>();
    flow.parameters().zero_grad();
    if (!std::isfinite(value)) {
      ++skipped;
      continue;
    }
    loss.backward();
    const double norm = flow.parameters().flat_grad().norm().item<double>();
    if (!std::isfinite(norm)) {
      ++skipped;
      continue;
    }
    // torch.nn.utils.clip_grad_norm_: scale by max_norm / (norm + 1e-6) when above.
    if (norm > config.grad_clip_norm) {
      torch::NoGradGuard no_grad;
      flow.parameters().flat_grad().mul_(config.grad_clip_norm / (norm + 1e-6));
    }
    adam.step();
    sum += value;
    ++batches;
  }
  return batches ? sum / batches : std::numeric_limits<double>::quiet_NaN();
}

void copy_values(torch::Tensor to, const torch::Tensor& from) {
  torch::NoGradGuard no_grad;
  to.copy_(from);
}

FlowFitState fresh_state(const RealNvp& flow, torch::Generator& gen, bool keep_best) {
  FlowFitState st;
  st.params = flow.parameters().flat().detach().clone();
  if (keep_best) st.best_params = st.params.clone();
  st.generator_state = gen.get_state();
  st.best_val = std::numeric_limits<double>::infinity();
  return st;
}

void restore_state(const FlowFitState& st, RealNvp& flow, FlatAdam& adam, torch::Generator& gen) {
  if (st.params.numel() != flow.parameters().numel())
    throw std::invalid_argument("fit_flow: the state to resume has " +
                                std::to_string(st.params.numel()) + " parameters, the flow " +
                                std::to_string(flow.parameters().numel()));
  copy_values(flow.parameters().flat(), st.params);
  adam.set_state(st.exp_avg, st.exp_avg_sq, st.adam_steps);
  gen.set_state(st.generator_state);
}

void capture_state(FlowFitState& st, const RealNvp& flow, const FlatAdam& adam,
                   const torch::Generator& gen) {
  st.params = flow.parameters().flat().detach().clone();
  st.exp_avg = adam.exp_avg().clone();
  st.exp_avg_sq = adam.exp_avg_sq().clone();
  st.adam_steps = adam.steps();
  st.generator_state = gen.get_state();
}

}  // namespace

FlowFitResult fit_flow(RealNvp& flow, const torch::Tensor& data, const FlowFitConfig& config,
                       const FlowFitHooks& hooks) {
  using clock = std::chrono::steady_clock;
  if (data.dim() != 2 || data.size(1) != flow.shape().dim)
    throw std::invalid_argument("fit_flow: data must be [n, " + std::to_string(flow.shape().dim) +
                                "]");
  torch::Generator gen = at::detail::createCPUGenerator(config.seed);
  const int64_t n = data.size(0);
  const int64_t n_val = std::max<int64_t>(1, static_cast<int64_t>(config.val_fraction * n));
  const torch::Tensor shuffled = data.to(flow.dtype()).index_select(0, torch::randperm(n, gen));
  const torch::Tensor val = shuffled.narrow(0, 0, n_val);
  const torch::Tensor train = shuffled.narrow(0, n_val, n - n_val).contiguous();

  FlatAdam adam(&flow.parameters(), {config.learning_rate});
  FlowFitState st = fresh_state(flow, gen, config.keep_best);
  if (hooks.resume) {
    st = *hooks.resume;
    restore_state(st, flow, adam, gen);
  }
  FlowFitResult result;
  const double seconds_before = st.curve.empty() ? 0.0 : st.curve.back().seconds;
  const auto start = clock::now();
  bool early_stop = false;
  while (st.epochs_done < config.max_epochs && !early_stop && !result.stopped) {
    FlowEpoch e;
    e.epoch = st.epochs_done + 1;
    e.train_nll = train_epoch(flow, adam, train, config, gen, st.skipped_steps);
    {
      torch::NoGradGuard no_grad;
      e.val_nll = flow_nll(flow, val, config.prior_sigma).mean().item<double>();
    }
    e.seconds = seconds_before + std::chrono::duration<double>(clock::now() - start).count();
    st.curve.push_back(e);
    st.epochs_done = e.epoch;
    if (hooks.on_epoch) hooks.on_epoch(e);
    if (std::isfinite(e.val_nll) && e.val_nll < st.best_val - config.min_delta) {
      st.best_val = e.val_nll;
      st.best_epoch = e.epoch;
      if (config.keep_best) copy_values(st.best_params, flow.parameters().flat());
      st.since_best = 0;
    } else if (++st.since_best >= config.patience && config.keep_best) {
      early_stop = true;
    }
    result.stopped = hooks.stop_requested && hooks.stop_requested();
    const bool last = st.epochs_done >= config.max_epochs || early_stop || result.stopped;
    if (hooks.on_checkpoint &&
        (last || (hooks.checkpoint_every > 0 && e.epoch % hooks.checkpoint_every == 0))) {
      capture_state(st, flow, adam, gen);
      hooks.on_checkpoint(st);
    }
  }
  if (config.keep_best) copy_values(flow.parameters().flat(), st.best_params);
  result.curve = st.curve;
  result.best_epoch = st.best_epoch;
  result.train_size = train.size(0);
  result.val_size = n_val;
  result.skipped_steps = st.skipped_steps;
  result.validity = flow_validity(flow, train, val, 10000, gen, config.prior_sigma);
  return result;
}

namespace {

std::string dtype_name(torch::Dtype d) { return d == torch::kFloat64 ? "float64" : "float32"; }

}  // namespace

void save_flow(const std::string& path, const RealNvp& flow, const FlowNormalisation& norm) {
  CheckpointWriter writer(path);
  const FlowShape& s = flow.shape();
  writer.add("manifest",
             format_manifest({{"format_version", std::to_string(kCheckpointFormatVersion)},
                              {"kind", "realnvp_flow"},
                              {"dim", std::to_string(s.dim)},
                              {"couplings", std::to_string(s.couplings)},
                              {"hidden", std::to_string(s.hidden)},
                              {"dtype", dtype_name(flow.dtype())}}));
  ByteWriter p;
  const torch::Tensor values = flow.parameters().flat().to(torch::kFloat64).contiguous();
  p.put<int64_t>(values.numel());
  p.put_bytes(values.data_ptr<double>(), static_cast<size_t>(values.numel()) * sizeof(double));
  writer.add("flow.params", p.bytes());
  ByteWriter n;
  n.put<double>(norm.eps);
  for (const auto* v : {&norm.mean, &norm.std}) {
    n.put<int64_t>(static_cast<int64_t>(v->size()));
    n.put_bytes(v->data(), v->size() * sizeof(double));
  }
  writer.add("flow.normalisation", n.bytes());
  writer.commit();
}

FittedFlow load_flow(const std::string& path, torch::Dtype dtype) {
  CheckpointReader reader(path);
  const Manifest m = parse_manifest(reader.section("manifest"));
  auto field = [&](const char* key) {
    auto it = m.find(key);
    if (it == m.end())
      throw qavatar_msgs::ConfigError("flow file " + path + ": manifest lacks '" + key + "'");
    return it->second;
  };
  if (field("kind") != "realnvp_flow")
    throw qavatar_msgs::ConfigError("file " + path + " is not a flow (kind '" + field("kind") +
                                    "', expected 'realnvp_flow')");
  FlowShape shape{std::stoll(field("dim")), std::stoll(field("couplings")),
                  std::stoll(field("hidden"))};
  torch::Generator g = at::detail::createCPUGenerator(0);
  FittedFlow out{RealNvp(shape, g, dtype), FlowNormalisation{}};
  ByteReader p(reader.section("flow.params"), path + ": flow.params");
  const auto count = p.get<int64_t>();
  if (count != out.flow.parameters().numel())
    throw CheckpointError(path + ": flow.params has " + std::to_string(count) +
                          " values, the shape needs " +
                          std::to_string(out.flow.parameters().numel()));
  torch::Tensor values = torch::empty({count}, torch::kFloat64);
  p.get_bytes(values.data_ptr<double>(), static_cast<size_t>(count) * sizeof(double));
  {
    torch::NoGradGuard no_grad;
    torch::Tensor flat = out.flow.parameters().flat();
    flat.copy_(values);
  }
  ByteReader n(reader.section("flow.normalisation"), path + ": flow.normalisation");
  out.normalisation.eps = n.get<double>();
  for (auto* v : {&out.normalisation.mean, &out.normalisation.std}) {
    const auto size = n.get<int64_t>();
    if (size != shape.dim)
      throw CheckpointError(path + ": normalisation has " + std::to_string(size) + " dims, flow " +
                            std::to_string(shape.dim));
    v->resize(static_cast<size_t>(size));
    n.get_bytes(v->data(), v->size() * sizeof(double));
  }
  return out;
}

}  // namespace qavatar_core
