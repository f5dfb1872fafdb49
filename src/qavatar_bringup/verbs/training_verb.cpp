#include "training_verb.hpp"

#include <iostream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/source_manifest.hpp"
#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;

namespace qavatar_bringup {

namespace {

std::vector<Flag> verb_flags(const TrainingVerb& verb) {
  std::vector<Flag> f = training_flags();
  if (!verb.with_method) return f;
  f.push_back({"--source", "source", true, "source directory (several: comma-separated)"});
  std::string methods;
  for (const std::string& m : qc::method_names()) methods += (methods.empty() ? "" : " | ") + m;
  f.push_back({"--method", "qavatar.method", true, methods});
  return f;
}

// The default run directory: runs/<task>_<robot>_s<seed>, or with a method
// runs/transfer_<task>_<robot>_<method>_s<seed>.
std::string default_out(const TrainingVerb& verb, const std::string& task, const std::string& robot,
                        const qc::TrainingRunConfig& c) {
  const std::string seed = "_s" + std::to_string(c.seed);
  if (!verb.with_method) return "runs/" + task + "_" + robot + seed;
  return "runs/transfer_" + task + "_" + robot + "_" + c.method.method + seed;
}

// The source must fit its own task as this build defines it (dims, task version).
void check_sources(const qc::TrainingRunConfig& c) {
  for (const std::string& dir : c.sources) {
    const qc::SourceManifest m = qc::read_source_manifest(dir);
    qc::require_source_fits(m, qavatar_sim::make_env(m.task, m.robot)->spec());
  }
}

}  // namespace

int run_training_verb(const TrainingVerb& verb, int argc, char** argv) {
  const std::string program = "qavatar " + verb.name;
  return qm::guarded_main(program, [&] {
    const std::vector<Flag> flags = verb_flags(verb);
    qm::Parameters params(verb.name);
    declare_training_parameters(params, "door", verb.default_robot, verb.with_method);
    if (parse_verb_args(params, flags, argc, argv)) {
      std::cout << "usage: " << program << " " << verb.usage << "\n\n"
                << flags_help(flags) << "\n"
                << params.help();
      return 0;
    }
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    qc::TrainingRunConfig config = qc::training_run_config_from_parameters(params);
    if (config.out.empty()) config.out = default_out(verb, task, robot, config);

    // Everything that can be wrong with the configuration or the sources fails here.
    const auto env_config = qavatar_sim::task_config_from_parameters(params, "env.");
    auto train_env = qavatar_sim::make_env(task, robot, env_config);
    auto eval_env = qavatar_sim::make_env(task, robot, env_config);
    qc::validate(config);
    check_sources(config);

    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));
    report_blas(program);
    qc::TrainingRun run(config, qc::sac_dims_from_spec(train_env->spec()), train_env.get(),
                        eval_env.get());
    if (run.resume_if_requested())
      std::cerr << program << ": resumed " << config.out << " at step " << run.trainer().steps()
                << "\n";
    record_run(config.out, params, argc, argv);
    const std::string source =
        config.sources.empty() ? "" : ", source " + params.get<std::string>("source");
    std::cerr << program << ": " << config.method.method << " on " << task << "/" << robot
              << " (obs " << train_env->spec().observation_space.dim() << ", act "
              << train_env->spec().action_space.dim() << ")" << source << ", "
              << config.trainer.total_steps << " steps, seed " << config.seed << ", run directory "
              << config.out << "\n";
    run_with_progress(program, run);
    return 0;
  });
}

}  // namespace qavatar_bringup
