// RealNVP flow, its prior and fit, the mapping network and the source decoder.
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include "qavatar_core/nn/torch_api.hpp"

#include <cmath>
#include <filesystem>

#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/nn/flow.hpp"
#include "qavatar_core/nn/mapping.hpp"
#include "qavatar_msgs/errors.hpp"

namespace qc = qavatar_core;

namespace {

torch::Generator gen(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

// A flow at its initialisation (torch.nn.Linear's): already far from the identity.
qc::RealNvp perturbed_flow(int64_t dim, torch::Dtype dtype, uint64_t seed) {
  torch::Generator g = gen(seed);
  return qc::RealNvp({dim, 6, 32}, g, dtype);
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("qavatar_test_flow_" + name + "." + std::to_string(::getpid())))
      .string();
}

}  // namespace

TEST(Flow, InverseUndoesForwardForStateActionAndJointSizes) {
  for (int64_t dim : {8, 46, 54}) {
    qc::RealNvp flow = perturbed_flow(dim, torch::kFloat32, 1);
    torch::Generator g = gen(2);
    const torch::Tensor x = torch::randn({64, dim}, g, torch::TensorOptions());
    torch::NoGradGuard no_grad;
    const torch::Tensor z = flow.forward(x).first;
    ASSERT_GT((z - x).abs().max().item<double>(), 1e-2) << "the flow must not be the identity";
    const torch::Tensor back = flow.inverse(z);
    EXPECT_LT((back - x).abs().max().item<double>(), 1e-4) << "dim " << dim;
  }
}

TEST(Flow, LogDetEqualsFiniteDifferenceJacobian) {
  const int64_t d = 4;
  qc::RealNvp flow = perturbed_flow(d, torch::kFloat64, 3);
  torch::Generator g = gen(4);
  const torch::Tensor x = torch::randn({1, d}, g, torch::TensorOptions().dtype(torch::kFloat64));
  torch::NoGradGuard no_grad;
  const double log_det = flow.forward(x).second.item<double>();
  torch::Tensor jac = torch::empty({d, d}, torch::kFloat64);
  const double h = 1e-6;
  for (int64_t j = 0; j < d; ++j) {
    torch::Tensor e = torch::zeros({1, d}, torch::kFloat64);
    e[0][j] = h;
    const torch::Tensor col = (flow.forward(x + e).first - flow.forward(x - e).first) / (2 * h);
    jac.select(1, j).copy_(col[0]);
  }
  const double fd = std::log(std::abs(torch::det(jac).item<double>()));
  EXPECT_NEAR(log_det, fd, 1e-5);
  EXPECT_GT(std::abs(log_det), 0.1) << "a trivial log-det would pass vacuously";
}

TEST(Flow, MollifiedUniformPriorIsFlatInsideTheBoxAndSteepOutside) {
  const torch::Tensor z =
      torch::tensor({{0.0, 0.99}, {-1.0, 1.0}, {1.0 + 1e-4, 0.0}}, torch::kFloat64);
  const torch::Tensor lp = qc::mollified_uniform_log_prob(z, 1e-4);
  const double inside = -0.5 * std::log(2 * M_PI);
  EXPECT_NEAR(lp[0].item<double>(), inside, 1e-12);
  EXPECT_NEAR(lp[1].item<double>(), inside, 1e-12);
  EXPECT_NEAR(lp[2].item<double>(), inside - 0.5, 1e-6);  // violation of one sigma
}

TEST(Flow, FitToABoxUniformSampleMapsTheLatentBoxInsideTheData) {
  // Data: uniform on the box [-0.5, 1.5] x [0, 2]. The stiff prior makes the flow approach the
  // box from inside, slowly, and which epoch has the best validation NLL depends on rounding:
  // measured accuracy at 300 epochs under six OpenBLAS kernels 0.985 (Haswell, Zen), 0.989
  // (Sandybridge, Nehalem, Prescott), 0.9985 (SkylakeX); untrained 0.31. Hence 0.97, not the
  // 0.99 of one kernel. (In 3-D the same short fit reaches 0.96-0.98.)
  torch::Generator g = gen(5);
  const torch::Tensor u = torch::rand({4000, 2}, g, torch::TensorOptions());
  const torch::Tensor lo = torch::tensor({-0.5, 0.0}).to(torch::kFloat32);
  const torch::Tensor data = lo + 2.0 * u;
  torch::Generator init = gen(6);
  qc::RealNvp flow({2, 6, 32}, init);
  torch::Generator probe = gen(7);
  const qc::FlowValidity untrained = qc::flow_validity(flow, data, data, 10000, probe);
  ASSERT_LT(untrained.accuracy, 0.5) << "the check would pass without a fit";
  qc::FlowFitConfig config;
  config.learning_rate = 1e-3;
  config.batch_size = 256;
  config.max_epochs = 300;
  config.patience = 300;
  const qc::FlowFitResult r = qc::fit_flow(flow, data, config);
  ASSERT_EQ(r.curve.size(), 300u);
  EXPECT_LT(r.curve[r.best_epoch - 1].val_nll, r.curve.front().val_nll) << "the fit did not learn";
  EXPECT_GE(r.validity.accuracy, 0.97) << "latent box samples outside the data's bounding box";
  EXPECT_GE(r.validity.recall, 0.95);
  EXPECT_EQ(r.val_size + r.train_size, 4000);
  EXPECT_EQ(r.val_size, 200);  // the 95/5 split
}

namespace {

torch::Tensor box_data(int64_t n, uint64_t seed) {
  torch::Generator g = gen(seed);
  return torch::rand({n, 3}, g, torch::TensorOptions()) * 2.0 - 1.0;
}

qc::FlowFitConfig short_fit(int64_t epochs) {
  qc::FlowFitConfig c;
  c.learning_rate = 1e-3;
  c.batch_size = 64;
  c.max_epochs = epochs;
  c.seed = 3;
  return c;
}

}  // namespace

TEST(Flow, AFitStoppedCheckpointedAndResumedEndsExactlyAsOneUninterruptedFit) {
  const torch::Tensor data = box_data(600, 11);
  qc::FlowFitConfig config = short_fit(6);
  config.keep_best = false;
  qc::RealNvp whole = perturbed_flow(3, torch::kFloat32, 12);
  const qc::FlowFitResult uninterrupted = qc::fit_flow(whole, data, config);

  const std::string path = temp_path("fitstate");
  const std::string digest = qc::tensor_digest(data);
  qc::RealNvp first = perturbed_flow(3, torch::kFloat32, 12);
  qc::FlowFitHooks stop_after_3;
  int64_t epochs_seen = 0;
  stop_after_3.on_epoch = [&](const qc::FlowEpoch&) { ++epochs_seen; };
  stop_after_3.stop_requested = [&] { return epochs_seen == 3; };
  stop_after_3.on_checkpoint = [&](const qc::FlowFitState& st) {
    qc::save_flow_fit_state(path, st, first, digest);
  };
  const qc::FlowFitResult part1 = qc::fit_flow(first, data, config, stop_after_3);
  EXPECT_TRUE(part1.stopped);
  ASSERT_EQ(part1.curve.size(), 3u);

  qc::RealNvp second = perturbed_flow(3, torch::kFloat32, 99);  // other weights: all restored
  const qc::FlowFitState state = qc::load_flow_fit_state(path, second, digest);
  EXPECT_EQ(state.epochs_done, 3);
  qc::FlowFitHooks resume;
  resume.resume = &state;
  const qc::FlowFitResult part2 = qc::fit_flow(second, data, config, resume);
  EXPECT_FALSE(part2.stopped);
  ASSERT_EQ(part2.curve.size(), 6u) << "the resumed curve holds the first process's epochs too";
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(part2.curve[i].train_nll, uninterrupted.curve[i].train_nll) << "epoch " << i + 1;
    EXPECT_EQ(part2.curve[i].val_nll, uninterrupted.curve[i].val_nll) << "epoch " << i + 1;
  }
  EXPECT_TRUE(torch::equal(second.parameters().flat(), whole.parameters().flat()))
      << "resumed parameters differ from the uninterrupted fit's";
  std::filesystem::remove(path);
}

TEST(Flow, TheAuthorsScheduleRunsEveryEpochAndKeepsTheFinalWeights) {
  const torch::Tensor data = box_data(600, 13);
  qc::FlowFitConfig config = short_fit(5);
  config.patience = 1;
  config.min_delta = 1e9;  // no epoch after the first counts as an improvement
  qc::RealNvp early = perturbed_flow(3, torch::kFloat32, 14);
  const qc::FlowFitResult stopped = qc::fit_flow(early, data, config);
  EXPECT_EQ(stopped.curve.size(), 2u) << "patience 1 stops the early-stopped schedule";
  EXPECT_EQ(stopped.best_epoch, 1);

  config.keep_best = false;
  qc::RealNvp authors = perturbed_flow(3, torch::kFloat32, 14);
  torch::Tensor last;
  qc::FlowFitHooks hooks;
  hooks.on_checkpoint = [&](const qc::FlowFitState& st) { last = st.params.clone(); };
  const qc::FlowFitResult full = qc::fit_flow(authors, data, config, hooks);
  EXPECT_EQ(full.curve.size(), 5u) << "no early stop";
  EXPECT_EQ(full.best_epoch, 1);
  ASSERT_TRUE(last.defined()) << "the end of a fit is checkpointed";
  EXPECT_TRUE(torch::equal(authors.parameters().flat(), last)) << "the final weights are kept";
  EXPECT_FALSE(torch::equal(authors.parameters().flat(), early.parameters().flat()))
      << "final and best-epoch weights should differ after four more epochs";
}

TEST(Flow, AFitStateRefusesOtherDataAndOtherFlowsByName) {
  const torch::Tensor data = box_data(200, 15);
  const std::string path = temp_path("fitstate_refuse");
  qc::RealNvp flow = perturbed_flow(3, torch::kFloat32, 16);
  qc::FlowFitHooks hooks;
  hooks.on_checkpoint = [&](const qc::FlowFitState& st) {
    qc::save_flow_fit_state(path, st, flow, qc::tensor_digest(data));
  };
  qc::fit_flow(flow, data, short_fit(1), hooks);
  const std::string other = qc::tensor_digest(box_data(200, 17));
  ASSERT_NE(other, qc::tensor_digest(data));
  try {
    qc::load_flow_fit_state(path, flow, other);
    ADD_FAILURE() << "a state of other data was accepted";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("other data"), std::string::npos) << e.what();
  }
  torch::Generator g = gen(1);
  qc::RealNvp wider({3, 6, 48}, g);
  try {
    qc::load_flow_fit_state(path, wider, qc::tensor_digest(data));
    ADD_FAILURE() << "a state of another flow shape was accepted";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("3x6x32"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Flow, SavedFlowLoadsBackWithItsNormalisation) {
  qc::RealNvp flow = perturbed_flow(5, torch::kFloat32, 7);
  torch::Generator g = gen(8);
  const torch::Tensor raw = torch::randn({100, 5}, g, torch::TensorOptions()) * 3.0 + 1.0;
  const qc::FlowNormalisation norm = qc::FlowNormalisation::of_data(raw);
  const std::string path = temp_path("roundtrip.ckpt");
  qc::save_flow(path, flow, norm);
  const qc::FittedFlow loaded = qc::load_flow(path);
  torch::NoGradGuard no_grad;
  const torch::Tensor z = torch::rand({10, 5}, g, torch::TensorOptions()) * 2 - 1;
  EXPECT_LT((loaded.flow.inverse(z) - flow.inverse(z)).abs().max().item<double>(), 1e-6);
  ASSERT_EQ(loaded.normalisation.mean.size(), 5u);
  EXPECT_DOUBLE_EQ(loaded.normalisation.mean[2], norm.mean[2]);
  EXPECT_NEAR(norm.normalise(raw).std(0, false).mean().item<double>(), 1.0, 1e-5);
  std::filesystem::remove(path);
}

TEST(Flow, AFileThatIsNotAFlowIsRefusedByName) {
  const std::string path = temp_path("not_a_flow.ckpt");
  qc::CheckpointWriter w(path);
  w.add("manifest", qc::format_manifest({{"kind", "something_else"}}));
  w.commit();
  try {
    qc::load_flow(path);
    FAIL() << "expected ConfigError";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("something_else"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(qc::load_flow(temp_path("missing.ckpt")), qc::CheckpointError);
}

TEST(Mapping, OutputIsALatentInsideTheOpenBoxAndGradientsReachTheAction) {
  torch::Generator g = gen(9);
  qc::MappingNetwork m(51, 7, 54, g);
  const torch::Tensor obs = torch::randn({16, 51}, g, torch::TensorOptions()) * 10;
  const torch::Tensor act = torch::rand({16, 7}, g, torch::TensorOptions()).requires_grad_(true);
  const torch::Tensor z = m.forward(obs, act, /*frozen=*/true);
  EXPECT_EQ(z.size(1), 54);
  EXPECT_LT(z.abs().max().item<double>(), 1.0);
  z.sum().backward();
  EXPECT_GT(act.grad().abs().sum().item<double>(), 0.0);
  EXPECT_EQ(m.parameters().flat_grad().abs().sum().item<double>(), 0.0)
      << "a frozen forward must not train the mapping";
}

TEST(Mapping, DecoderGivesSourceStatesDenormalisedAndActionsClipped) {
  torch::Generator g = gen(10);
  qc::FlowNormalisation sn;
  sn.mean = {10.0, -5.0, 0.0};
  sn.std = {2.0, 1.0, 0.5};
  qc::FittedFlow state{qc::RealNvp({3, 2, 8}, g), sn};
  qc::FittedFlow action{qc::RealNvp({2, 2, 8}, g), qc::FlowNormalisation::identity(2)};
  {
    torch::NoGradGuard no_grad;
    torch::Tensor p = action.flow.parameters().flat();
    p.mul_(20.0);  // an action flow that overshoots the action box
  }
  const qc::SourceDecoder decoder =
      qc::SourceDecoder::separate(std::move(state), std::move(action));
  torch::NoGradGuard no_grad;
  const torch::Tensor z = torch::rand({200, 5}, g, torch::TensorOptions()) * 2 - 1;
  const torch::Tensor x = decoder.decode(z);
  ASSERT_EQ(x.size(1), 5);
  EXPECT_LE(x.narrow(1, 3, 2).abs().max().item<double>(), 1.0);
  EXPECT_GT(x.select(1, 0).mean().item<double>(), 5.0) << "state not de-normalised";
}
