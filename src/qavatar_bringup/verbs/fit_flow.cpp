// qavatar fit-flow: fits a source directory's normalizing flows (state and action, or one joint
// (s, a) flow) to stochastic rollouts of its actor in its own task, and records them, their fit
// curves and validation figures in the directory and its manifest.yaml.
#include <algorithm>
#include <iostream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/source_flows.hpp"
#include "qavatar_core/rl/source_manifest.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/registry.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using qavatar_bringup::Flag;

namespace {

const std::vector<Flag> kFlags = {
    {"--source", "source", true, "source directory (manifest.yaml, sac.ckpt)"},
    {"--profile", "profile", true, "flow profile: paper (256-wide nets) | cpu (64-wide)"},
    {"--samples", "samples", true, "(s, a) pairs from stochastic rollouts"},
    {"--max-epochs", "max_epochs", true, "upper bound on epochs"},
    {"--patience", "patience", true, "epochs without validation improvement before stopping"},
    {"--learning-rate", "learning_rate", true, "Adam learning rate"},
    {"--joint", "joint", false, "one (s, a) flow instead of separate state and action flows"},
    {"--float64", "float64", false, "fit in float64 (the authors' precision)"},
    {"--schedule", "schedule", true,
     "early_stop (patience, best epoch kept) | authors (lr 1e-5, 5000 epochs, final weights)"},
    {"--part", "part", true, "fit only this part: state | action | joint (one process per part)"},
    {"--resume", "resume", false, "continue each part from its .fitstate file"},
    {"--checkpoint-every", "checkpoint_every", true, "epochs between .fitstate writes"},
    {"--state-dir", "state_dir", true, "where the .fitstate files go (default: the source dir)"},
    {"--seed", "seed", true, "seed of the rollouts, split and initialisation"},
    {"--threads", "threads", true, "LibTorch and BLAS threads"},
};

void declare_fit_flow_parameters(qm::Parameters& params) {
  const qc::FlowProfile d;
  params.declare("source", std::string(), "source directory (manifest.yaml, sac.ckpt)");
  params.declare_choice("profile", d.name, {"paper", "cpu"},
                        "flow widths: paper = 6 couplings of 256-wide nets, cpu = 64-wide");
  params.declare_range("samples", d.samples, 100, 1e8, "(s, a) pairs collected");
  params.declare_range("max_epochs", d.max_epochs, 1, 1e6, "upper bound on epochs");
  params.declare_range("patience", d.patience, 1, 1e6,
                       "epochs without validation improvement before stopping");
  params.declare_range("learning_rate", d.learning_rate, 1e-9, 1.0, "Adam learning rate");
  params.declare_range("batch_size", d.batch_size, 1, 1e6, "minibatch size");
  params.declare("joint", false, "one (s, a) flow instead of separate state and action flows");
  params.declare("float64", false, "fit in float64 (the authors' precision)");
  params.declare_choice("schedule", d.schedule, {"early_stop", "authors"},
                        "early_stop: stop on patience, keep the best epoch; authors: Adam 1e-5 "
                        "for 5000 epochs (unless max_epochs / learning_rate are given), final "
                        "weights kept");
  params.declare("part", std::string(), "fit only this part: state, action or joint (empty: all)");
  params.declare("resume", false, "continue each part from its .fitstate file");
  params.declare_range("checkpoint_every", int64_t{10}, 1, 1e6, "epochs between .fitstate writes");
  params.declare("state_dir", std::string(), "directory of the .fitstate files (empty: --source)");
  params.declare_range("seed", int64_t{0}, 0, 1e15, "seed");
  params.declare_range("threads", int64_t{1}, 1, 64, "LibTorch and BLAS threads");
  qavatar_sim::declare_task_parameters(params, "env.");
}

// The profile, its schedule, and the settings given explicitly (a schedule sets its own epochs
// and learning rate; flags given explicitly still win).
qc::FlowProfile profile_from_parameters(const qm::Parameters& params) {
  qc::FlowProfile profile = qc::builtin_flow_profile(params.get<std::string>("profile"));
  qc::apply_flow_schedule(profile, params.get<std::string>("schedule"));
  profile.samples = params.get<int64_t>("samples");
  if (params.source("max_epochs") != "default")
    profile.max_epochs = params.get<int64_t>("max_epochs");
  if (params.source("learning_rate") != "default")
    profile.learning_rate = params.get<double>("learning_rate");
  profile.patience = params.get<int64_t>("patience");
  profile.batch_size = params.get<int64_t>("batch_size");
  profile.joint = params.get<bool>("joint");
  profile.float64 = params.get<bool>("float64");
  profile.seed = static_cast<uint64_t>(params.get<int64_t>("seed"));
  return profile;
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar fit-flow", [&] {
    qm::Parameters params("fit_flow");
    declare_fit_flow_parameters(params);
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout << "usage: qavatar fit-flow --source DIR [--profile paper|cpu] [--samples N] "
                   "[--max-epochs N] [--patience N] [--joint] [--float64]\n"
                   "       [--schedule early_stop|authors] [--part state|action|joint] "
                   "[--resume]\n\n"
                << qavatar_bringup::flags_help(kFlags) << "\n"
                << params.help();
      return 0;
    }
    const std::string dir = params.get<std::string>("source");
    if (dir.empty()) throw qm::ConfigError("--source DIR is required");
    const qc::FlowProfile profile = profile_from_parameters(params);
    const qc::SourceManifest m = qc::read_source_manifest(dir);
    auto env = qavatar_sim::make_env(m.task, m.robot,
                                     qavatar_sim::task_config_from_parameters(params, "env."));
    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));
    qavatar_bringup::report_blas("qavatar fit-flow");
    qm::ShutdownSignal shutdown;  // SIGINT/SIGTERM: checkpoint after this epoch and stop
    qc::FlowFitRun run;
    run.part = params.get<std::string>("part");
    run.state_dir = params.get<std::string>("state_dir");
    run.checkpoint_every = params.get<int64_t>("checkpoint_every");
    run.resume = params.get<bool>("resume");
    run.stop_requested = [&] { return shutdown.requested(); };
    const qc::SourceFlowReport report = qc::fit_source_flows(
        dir, *env, profile,
        [](const std::string& line) { std::cerr << "qavatar fit-flow: " << line << "\n"; }, run);
    const bool finished = std::all_of(report.flows.begin(), report.flows.end(),
                                      [](const qc::FittedFlowSummary& f) { return f.finished; });
    std::cerr << "qavatar fit-flow: flows '" << qc::flow_set_name(profile) << "' "
              << (finished ? "written" : "stopped early (--resume continues them), written")
              << " to " << dir << " and " << m.manifest_path << "\n";
    return 0;
  });
}
