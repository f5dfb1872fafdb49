#include "qavatar_core/nn/flat_parameters.hpp"

#include <cmath>
#include <stdexcept>

namespace qavatar_core {

namespace {

int64_t product(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::vector<int64_t> contiguous_strides(const std::vector<int64_t>& shape) {
  std::vector<int64_t> strides(shape.size(), 1);
  for (int64_t i = static_cast<int64_t>(shape.size()) - 2; i >= 0; --i) {
    strides[i] = strides[i + 1] * shape[i + 1];
  }
  return strides;
}

// A tensor on `flat`'s storage that is not an autograd view of it (so it can be a leaf).
torch::Tensor alias(const torch::Tensor& flat, int64_t offset, const std::vector<int64_t>& shape) {
  torch::NoGradGuard no_grad;
  return torch::empty({0}, flat.options())
      .set_(flat.storage(), flat.storage_offset() + offset, shape, contiguous_strides(shape));
}

}  // namespace

FlatParameters::FlatParameters(const std::vector<std::vector<int64_t>>& shapes, torch::Dtype dtype)
    : shapes_(shapes) {
  int64_t total = 0;
  for (const auto& s : shapes_) total += product(s);
  flat_ = torch::zeros({total}, dtype);
  flat_grad_ = torch::zeros({total}, dtype);
  int64_t offset = 0;
  for (const auto& s : shapes_) {
    torch::Tensor p = alias(flat_, offset, s);
    p.requires_grad_(true);
    p.mutable_grad() = alias(flat_grad_, offset, s);
    trainable_.push_back(p);
    frozen_.push_back(alias(flat_, offset, s));
    offset += product(s);
  }
}

void FlatParameters::zero_grad() { flat_grad_.zero_(); }

void FlatParameters::copy_from(const FlatParameters& other) {
  if (other.shapes_ != shapes_)
    throw std::invalid_argument("FlatParameters::copy_from: shapes differ");
  torch::NoGradGuard no_grad;
  flat_.copy_(other.flat_);
}

FlatAdam::FlatAdam(FlatParameters* params, Options options) : params_(params), options_(options) {
  exp_avg_ = torch::zeros_like(params->flat());
  exp_avg_sq_ = torch::zeros_like(params->flat());
  denom_ = torch::empty_like(params->flat());
}

void FlatAdam::step() {
  torch::NoGradGuard no_grad;
  ++step_;
  const torch::Tensor& grad = params_->flat_grad();
  const double bias_correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(step_));
  const double bias_correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(step_));
  exp_avg_.mul_(options_.beta1).add_(grad, 1.0 - options_.beta1);
  exp_avg_sq_.mul_(options_.beta2).addcmul_(grad, grad, 1.0 - options_.beta2);
  torch::sqrt_out(denom_, exp_avg_sq_);
  denom_.div_(std::sqrt(bias_correction2)).add_(options_.eps);
  // flat() is shared storage with the trainable leaves; update it through a plain alias.
  torch::Tensor values = params_->flat();
  if (options_.weight_decay > 0) values.mul_(1.0 - options_.lr * options_.weight_decay);
  values.addcdiv_(exp_avg_, denom_, -options_.lr / bias_correction1);
}

void FlatAdam::set_state(const torch::Tensor& exp_avg, const torch::Tensor& exp_avg_sq,
                         int64_t step) {
  torch::NoGradGuard no_grad;
  exp_avg_.copy_(exp_avg);
  exp_avg_sq_.copy_(exp_avg_sq);
  step_ = step;
}

void add_adam_state(StateList& l, std::string section, FlatAdam* optimiser) {
  const std::string name = section;
  l.add(
      std::move(section),
      [optimiser](ByteWriter& w) {
        w.put<int64_t>(optimiser->steps());
        put_tensor(w, optimiser->exp_avg());
        put_tensor(w, optimiser->exp_avg_sq());
      },
      [optimiser, name](ByteReader& r) -> std::function<void()> {
        const auto step = r.get<int64_t>();
        const int64_t n = optimiser->exp_avg().numel();
        const torch::Tensor m = get_tensor(r, n, name);
        const torch::Tensor v = get_tensor(r, n, name);
        return [optimiser, m, v, step] { optimiser->set_state(m, v, step); };
      });
}

}  // namespace qavatar_core
