// Networks: hand-computed values, shapes and dtypes, gradient plumbing of FlatParameters.
#include <gtest/gtest.h>

#include <cmath>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/nn/flat_parameters.hpp"
#include "qavatar_core/nn/mlp.hpp"
#include "qavatar_core/nn/tanh_gaussian_actor.hpp"
#include "qavatar_core/nn/twin_critic.hpp"

namespace qc = qavatar_core;

namespace {

torch::Generator seeded(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

void expect_shape(const torch::Tensor& t, std::vector<int64_t> shape) {
  EXPECT_EQ(t.sizes().vec(), shape);
  EXPECT_EQ(t.scalar_type(), torch::kFloat32);
}

TEST(TanhGaussianLogProb, MatchesClosedFormValues) {
  // Row 0: u = 0, mean = 0, log_std = 0: log N(0; 0, 1) = -0.5 log(2 pi) = -0.91893853,
  //   tanh correction log(1 - tanh(0)^2) = 0.
  // Row 1: u = 1, mean = 0.5, std = 0.5: z = 1, log N = -0.5 - log 0.5 - 0.91893853 = -0.72579135;
  //   log(1 - tanh(1)^2) = -2 log cosh(1) = -0.86756212; log pi = -0.72579135 + 0.86756212.
  // Row 2 (two dims summed): dims of rows 0 and 1 together.
  const torch::Tensor u = torch::tensor({{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}});
  const torch::Tensor mean = torch::tensor({{0.0f, 0.0f}, {0.5f, 0.0f}, {0.0f, 0.5f}});
  const float l = std::log(0.5f);
  const torch::Tensor log_std = torch::tensor({{0.0f, 0.0f}, {l, 0.0f}, {0.0f, l}});
  const torch::Tensor lp = qc::tanh_gaussian_log_prob(u, mean, log_std, qc::TanhCorrection::kExact);
  expect_shape(lp, {3});
  const double g = -0.91893853320467274;
  const double row1 = -0.72579135264472743 + 0.86756212;
  EXPECT_NEAR(lp[0].item<double>(), 2 * g, 1e-5);
  EXPECT_NEAR(lp[1].item<double>(), row1 + g, 1e-5);
  EXPECT_NEAR(lp[2].item<double>(), row1 + g, 1e-5);
}

TEST(TanhGaussianLogProb, StableWhenSaturated) {
  // u = 30: 1 - tanh(30)^2 underflows to 0 in float, the stable form gives
  // log(1 - tanh^2) = 2 (log 2 - 30 - softplus(-60)) = -58.6137056.
  const torch::Tensor u = torch::tensor({{30.0f}});
  const torch::Tensor lp = qc::tanh_gaussian_log_prob(
      u, torch::tensor({{30.0f}}), torch::tensor({{0.0f}}), qc::TanhCorrection::kExact);
  EXPECT_NEAR(lp.item<double>(), -0.91893853 + 58.6137056, 1e-3);
}

TEST(TanhGaussianLogProb, Sb3FormAddsEpsilonInsideTheLog) {
  // SB3 1.7: log pi = log N(u) - log(1 - tanh(u)^2 + 1e-6). At u = 1 (mean 1, std 1):
  //   log N = -0.91893853, 1 - tanh(1)^2 = 0.41997434, log(0.41997534) = -0.86755974.
  // Saturated (u = 30): the correction is capped at log(1e-6) = -13.8155106, where the exact
  // form gives -58.61: the two differ exactly there, and agree to ~2e-6 elsewhere.
  const torch::Tensor u = torch::tensor({{1.0f}, {30.0f}});
  const torch::Tensor mean = torch::tensor({{1.0f}, {30.0f}});
  const torch::Tensor log_std = torch::zeros({2, 1});
  const torch::Tensor sb3 = qc::tanh_gaussian_log_prob(u, mean, log_std);  // the default
  const torch::Tensor exact =
      qc::tanh_gaussian_log_prob(u, mean, log_std, qc::TanhCorrection::kExact);
  EXPECT_NEAR(sb3[0].item<double>(), -0.91893853 + 0.86755974, 1e-5);
  EXPECT_NEAR(sb3[1].item<double>(), -0.91893853 + 13.8155106, 1e-4);
  EXPECT_NEAR(exact[0].item<double>() - sb3[0].item<double>(), 0.86756212 - 0.86755974, 1e-5);
  EXPECT_GT(exact[1].item<double>() - sb3[1].item<double>(), 44.0);
}

TEST(TanhGaussianLogProb, DensityOverActionsIntegratesToOne) {
  // p(a) = exp(log pi(atanh a)) is a density on (-1, 1).
  const int n = 200000;
  const torch::Tensor a = torch::linspace(-1.0 + 1e-7, 1.0 - 1e-7, n, torch::kFloat64);
  const torch::Tensor u = torch::atanh(a).to(torch::kFloat32).unsqueeze(1);
  const torch::Tensor lp = qc::tanh_gaussian_log_prob(
      u, torch::full({n, 1}, 0.3f), torch::full({n, 1}, -0.5f), qc::TanhCorrection::kExact);
  const double integral = torch::trapz(torch::exp(lp.to(torch::kFloat64)), a).item<double>();
  EXPECT_NEAR(integral, 1.0, 2e-3);
}

TEST(Mlp, ForwardMatchesHandComputedValue) {
  // x = [1, 2]; h = relu(x W0 + b0) = relu([5, 0] + [0, -1]) = [5, 0]; y = h W1 + b1 = 5.5.
  auto gen = seeded(1);
  qc::Mlp mlp(qc::MlpSizes{2, {2}, 1}, 0, gen);
  {
    torch::NoGradGuard no_grad;
    const auto& p = mlp.parameters().frozen();
    torch::Tensor(p[0]).copy_(torch::tensor({{1.0f, -1.0f}, {2.0f, 0.5f}}));
    torch::Tensor(p[1]).copy_(torch::tensor({0.0f, -1.0f}));
    torch::Tensor(p[2]).copy_(torch::tensor({{1.0f}, {2.0f}}));
    torch::Tensor(p[3]).copy_(torch::tensor({0.5f}));
  }
  const torch::Tensor y = mlp.forward(torch::tensor({{1.0f, 2.0f}}));
  expect_shape(y, {1, 1});
  EXPECT_FLOAT_EQ(y.item<float>(), 5.5f);
  EXPECT_EQ(mlp.parameters().numel(), 2 * 2 + 2 + 2 + 1);
}

TEST(Mlp, InitialisationIsLinearDefaultUniform) {
  auto gen = seeded(2);
  qc::Mlp mlp(qc::MlpSizes{100, {50}, 3}, 0, gen);
  const auto& p = mlp.parameters().frozen();
  EXPECT_LE(p[0].abs().max().item<double>(), 0.1 + 1e-7);  // 1/sqrt(100)
  EXPECT_GT(p[0].abs().max().item<double>(), 0.09);
  EXPECT_LE(p[2].abs().max().item<double>(), 1.0 / std::sqrt(50.0) + 1e-7);
}

TEST(StackedMlp, EachMemberEqualsItsOwnMlp) {
  auto gen = seeded(3);
  qc::Mlp stacked(qc::MlpSizes{5, {8, 8}, 2}, 3, gen);
  const torch::Tensor x = torch::randn({4, 5}, gen);
  const torch::Tensor y = stacked.forward(x);
  expect_shape(y, {3, 4, 2});
  const auto& p = stacked.parameters().frozen();
  for (int64_t k = 0; k < 3; ++k) {
    std::vector<torch::Tensor> member;
    for (const auto& t : p)
      member.push_back(t.dim() == 3 && t.size(1) == 1 ? t[k].squeeze(0) : t[k]);
    const torch::Tensor yk = qc::mlp_forward(x, member);
    EXPECT_TRUE(torch::allclose(y[k], yk, 1e-5, 1e-6)) << "member " << k;
  }
}

TEST(FlatParameters, AutogradAccumulatesIntoTheFlatGradient) {
  auto gen = seeded(4);
  qc::Mlp mlp(qc::MlpSizes{3, {4}, 2}, 0, gen);
  const torch::Tensor x = torch::randn({6, 3}, gen);
  // Reference: independent leaf copies of the parameters.
  std::vector<torch::Tensor> copies;
  for (const auto& p : mlp.parameters().frozen()) copies.push_back(p.clone().requires_grad_(true));
  qc::mlp_forward(x, copies).square().sum().backward();
  mlp.parameters().zero_grad();
  mlp.forward(x).square().sum().backward();
  std::vector<torch::Tensor> grads;
  for (const auto& c : copies) grads.push_back(c.grad().reshape({-1}));
  EXPECT_TRUE(torch::allclose(mlp.parameters().flat_grad(), torch::cat(grads), 1e-5, 1e-6));
  // Frozen forward: gradient to the input only.
  mlp.parameters().zero_grad();
  const torch::Tensor xi = x.clone().requires_grad_(true);
  mlp.forward_frozen(xi).sum().backward();
  EXPECT_EQ(mlp.parameters().flat_grad().abs().sum().item<double>(), 0.0);
  EXPECT_GT(xi.grad().abs().sum().item<double>(), 0.0);
}

TEST(FlatAdam, MatchesTorchAdam) {
  auto gen = seeded(5);
  qc::Mlp mlp(qc::MlpSizes{3, {4}, 2}, 0, gen);
  std::vector<torch::Tensor> copies;
  for (const auto& p : mlp.parameters().frozen()) copies.push_back(p.clone().requires_grad_(true));
  torch::optim::Adam reference(copies, torch::optim::AdamOptions(1e-2));
  qc::FlatAdam adam(&mlp.parameters(), {1e-2});
  for (int step = 0; step < 5; ++step) {
    const torch::Tensor x = torch::randn({6, 3}, gen);
    reference.zero_grad();
    qc::mlp_forward(x, copies).square().sum().backward();
    reference.step();
    mlp.parameters().zero_grad();
    mlp.forward(x).square().sum().backward();
    adam.step();
  }
  std::vector<torch::Tensor> flat;
  for (const auto& c : copies) flat.push_back(c.detach().reshape({-1}));
  EXPECT_TRUE(torch::allclose(mlp.parameters().flat(), torch::cat(flat), 1e-6, 1e-7));
  EXPECT_EQ(adam.steps(), 5);
}

TEST(TanhGaussianActor, ShapesBoundsAndConsistentLogProb) {
  auto gen = seeded(6);
  qc::TanhGaussianActor actor(4, 3, {16, 16}, gen);
  const torch::Tensor obs = torch::randn({10, 4}, gen);
  auto [mean, log_std] = actor.distribution(obs);
  expect_shape(mean, {10, 3});
  expect_shape(log_std, {10, 3});
  const qc::ActorSample s = actor.sample(obs, gen);
  expect_shape(s.action, {10, 3});
  expect_shape(s.log_prob, {10});
  EXPECT_TRUE(s.action.requires_grad());
  EXPECT_LT(s.action.abs().max().item<double>(), 1.0);
  const torch::Tensor u = torch::atanh(s.action.detach().to(torch::kFloat64)).to(torch::kFloat32);
  EXPECT_TRUE(torch::allclose(s.log_prob.detach(),
                              qc::tanh_gaussian_log_prob(u, mean, log_std).detach(), 1e-3, 1e-3));
  const torch::Tensor det = actor.deterministic(obs);
  expect_shape(det, {10, 3});
  EXPECT_TRUE(torch::allclose(det, torch::tanh(mean)));
}

TEST(TanhGaussianActor, LogStdIsClamped) {
  auto gen = seeded(7);
  qc::TanhGaussianActor actor(2, 1, {4}, gen);
  const auto& p = actor.parameters().frozen();
  torch::NoGradGuard no_grad;
  torch::Tensor(p[2]).zero_();                               // last weight [4, 2]
  torch::Tensor(p[3]).copy_(torch::tensor({0.0f, 100.0f}));  // bias: mean 0, log-std 100
  EXPECT_FLOAT_EQ(actor.distribution(torch::zeros({1, 2})).second.item<float>(), 2.0f);
  torch::Tensor(p[3]).copy_(torch::tensor({0.0f, -100.0f}));
  EXPECT_FLOAT_EQ(actor.distribution(torch::zeros({1, 2})).second.item<float>(), -20.0f);
}

TEST(TwinCritic, ShapesTargetCopyAndPolyak) {
  auto gen = seeded(8);
  qc::TwinCritic critic(4, 2, {16, 16}, gen);
  const torch::Tensor obs = torch::randn({5, 4}, gen), act = torch::randn({5, 2}, gen);
  const torch::Tensor q = critic.q(obs, act);
  expect_shape(q, {2, 5});
  EXPECT_FALSE(torch::allclose(q[0], q[1]));  // members are initialised independently
  const torch::Tensor qf = critic.q_frozen(torch::cat({obs, act}, 1));
  expect_shape(qf, {2, 5});
  EXPECT_TRUE(torch::allclose(qf, q));
  expect_shape(critic.parameters().flat(), {critic.parameters().numel()});
  expect_shape(critic.parameters().flat_grad(), {critic.parameters().numel()});
  // Each member: (4 + 2) * 16 + 16 + 16 * 16 + 16 + 16 + 1 parameters.
  EXPECT_EQ(critic.parameters().numel(), 2 * ((6 * 16 + 16) + (16 * 16 + 16) + (16 + 1)));
  torch::NoGradGuard no_grad;
  expect_shape(critic.q_target(torch::cat({obs, act}, 1)), {2, 5});
  EXPECT_TRUE(torch::equal(critic.parameters().flat(), critic.target_parameters().flat()));
  const torch::Tensor before = critic.target_parameters().flat().clone();
  torch::Tensor(critic.parameters().flat()).add_(1.0);
  critic.soft_update(0.005);
  // target' = 0.995 target + 0.005 (target + 1) = target + 0.005
  EXPECT_TRUE(torch::allclose(critic.target_parameters().flat(), before + 0.005, 1e-6, 1e-6));
}

TEST(BlasBackend, NamesTheLibraryThatProvidesSgemm) {
  torch::mm(torch::ones({4, 4}), torch::ones({4, 4}));
  const std::string backend = qc::blas_backend();
  EXPECT_NE(backend, "none");
  EXPECT_FALSE(qc::blas_library_path().empty());
  std::cout << "blas_backend: " << backend << " (" << qc::blas_library_path() << ")\n";
}

}  // namespace
