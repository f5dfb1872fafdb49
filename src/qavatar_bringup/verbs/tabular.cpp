// qavatar tabular toy [--json] | qavatar tabular run [...]: the finite-MDP prototype of QAvatar
// (qavatar_core::tabular). `toy` prints the appendix grid's two candidate mappings with their
// dynamics-cycle-consistency and cross-domain Bellman losses; `run` runs Q-NPG / DQT / QAvatar
// on a generated MDP pair and prints the sub-optimality per iteration beside the bound.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "qavatar_core/tabular/grid_toy.hpp"
#include "qavatar_core/tabular/mdp_generator.hpp"
#include "qavatar_core/tabular/policy_evaluation.hpp"
#include "qavatar_core/tabular/qavatar.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/text.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace tab = qavatar_core::tabular;
using qavatar_bringup::Flag;

namespace {

constexpr const char* kUsage =
    "usage: qavatar tabular toy [--json]\n"
    "       qavatar tabular run [--method qnpg|dqt|qavatar|all] [--sources KINDS] [--alpha "
    "smooth|indicator]\n"
    "                           [--states S] [--actions A] [--branching B] [--gamma G]\n"
    "                           [--iterations T] [--samples N] [--seed S] [--seeds K] [--json]\n";

std::string json_strings(const std::vector<std::string>& v) { return nlohmann::json(v).dump(); }

// ---- toy ---------------------------------------------------------------------------------

struct ToyMapping {
  const char* key;
  const char* name;
  const tab::DomainMapping* m;
};

// The target's optimal trajectory as binary labels, and its image under a mapping.
std::vector<std::string> toy_path(const tab::GridToy& g) {
  std::vector<std::string> path;
  for (const auto& x : g.target_trajectory) path.push_back(g.target_labels[x.state]);
  path.push_back(g.target_labels[g.target_trajectory.back().next_state]);
  return path;
}
std::vector<std::string> toy_image(const tab::GridToy& g, const tab::DomainMapping& m) {
  std::vector<std::string> out;
  for (const auto& x : g.target_trajectory) out.push_back(g.source_labels[m.state[x.state]]);
  out.push_back(g.source_labels[m.state[g.target_trajectory.back().next_state]]);
  return out;
}

void print_toy_json(const tab::GridToy& g, const std::vector<ToyMapping>& rows) {
  nlohmann::ordered_json mappings = nlohmann::ordered_json::object();
  for (const auto& row : rows) {
    const auto l = tab::evaluate_mapping(g, *row.m);
    mappings[row.key] = {{"source_trajectory", toy_image(g, *row.m)},
                         {"cycle_loss", l.cycle_loss},
                         {"bellman_loss", l.bellman_loss},
                         {"max_abs_residual", l.max_abs_residual()},
                         {"residuals", l.residuals}};
  }
  const nlohmann::ordered_json out = {{"gamma", g.target.gamma},
                                      {"source_free_cells", g.source_labels},
                                      {"target_free_cells", g.target_labels},
                                      {"start", "(0,0)"},
                                      {"end", "(0,2)"},
                                      {"end_reward", 1},
                                      {"treasure", "(2,2)"},
                                      {"treasure_reward", 0.5},
                                      {"target_optimal_trajectory", toy_path(g)},
                                      {"mappings", mappings}};
  std::printf("%s\n", out.dump().c_str());
}

void print_toy_table(const tab::GridToy& g, const std::vector<ToyMapping>& rows) {
  std::printf("appendix toy: 3x3 grid, actions up/right, gamma %.2f\n", g.target.gamma);
  std::printf("  source free cells (decimal): %s\n", json_strings(g.source_labels).c_str());
  std::printf("  target free cells (binary):  %s\n", json_strings(g.target_labels).c_str());
  std::printf(
      "  start (0,0); end (0,2): +1 on arrival; treasure (2,2): +0.5 on first arrival, "
      "no move leaves it\n");
  std::printf("  (target: start (0,0,0,0), end (0,0,1,1), treasure (1,1,1,1))\n");
  std::printf("  target optimal trajectory: %s\n\n", json_strings(toy_path(g)).c_str());
  std::printf("%-12s %-40s %11s %13s %14s  residuals\n", "mapping", "source trajectory",
              "cycle loss", "Bellman loss", "max|residual|");
  for (const auto& row : rows) {
    const auto l = tab::evaluate_mapping(g, *row.m);
    std::string res;
    char buf[32];
    for (double r : l.residuals) {
      std::snprintf(buf, sizeof buf, " %+.4f", r);
      res += buf;
    }
    std::printf("%-12s %-40s %11.6f %13.6f %14.6f %s\n", row.name,
                json_strings(toy_image(g, *row.m)).c_str(), l.cycle_loss, l.bellman_loss,
                l.max_abs_residual(), res.c_str());
  }
  std::printf(
      "\nBellman loss: mean squared cross-domain residual over the 4 transitions; cycle "
      "loss: total variation between mapped target and source next states.\n");
}

int toy(int argc, const char* const* argv) {
  const std::vector<Flag> flags = {{"--json", "json", false, "print one JSON object"}};
  qm::Parameters params("tabular");
  params.declare("json", false, "print one JSON object instead of a table");
  if (qavatar_bringup::parse_verb_args(params, flags, argc, argv)) {
    std::cout << kUsage << "\n" << qavatar_bringup::flags_help(flags);
    return 0;
  }
  const auto g = tab::make_grid_toy();
  const std::vector<ToyMapping> rows = {{"traj_a", "onto Traj-A", &g.onto_traj_a},
                                        {"traj_b", "onto Traj-B", &g.onto_traj_b}};
  if (params.get<bool>("json")) {
    print_toy_json(g, rows);
  } else {
    print_toy_table(g, rows);
  }
  return 0;
}

// ---- run ---------------------------------------------------------------------------------

const std::vector<Flag> kRunFlags = {
    {"--method", "method", true, "qnpg | dqt | qavatar | all"},
    {"--sources", "sources", true,
     "source kinds, comma-separated: same,negated,permuted,unrelated"},
    {"--alpha", "alpha", true, "QAvatar's weight rule: smooth | indicator"},
    {"--states", "states", true, "target states S"},
    {"--actions", "actions", true, "target actions A"},
    {"--branching", "branching", true, "successor states per (s, a)"},
    {"--gamma", "gamma", true, "discount factor"},
    {"--iterations", "iterations", true, "NPG iterations T"},
    {"--samples", "samples", true, "on-policy samples per iteration N"},
    {"--reward-noise", "reward_noise", true, "std of Gaussian noise on sampled rewards"},
    {"--sweeps", "sweeps", true, "coordinate-descent sweeps of the mapping fit"},
    {"--seed", "seed", true, "seed of the sampling"},
    {"--mdp-seed", "mdp_seed", true, "seed of the (first) generated MDP"},
    {"--seeds", "seeds", true, "MDPs to run (seeds mdp_seed.., sampling seeds seed..): means"},
    {"--every", "every", true, "print every k-th iteration"},
    {"--json", "json", false, "print one JSON object"},
};

void declare_run(qm::Parameters& p) {
  p.declare_choice("method", "all", {"qnpg", "dqt", "qavatar", "all"}, "method(s) to run");
  p.declare("sources", std::string("same"), "source MDP kinds derived from the target");
  p.declare_choice("alpha", "smooth", {"smooth", "indicator"}, "QAvatar's weight rule");
  p.declare_range("states", int64_t{4}, 1, 200, "target states");
  p.declare_range("actions", int64_t{2}, 1, 20, "target actions");
  p.declare_range("branching", int64_t{2}, 1, 200, "successor states per pair (<= states)");
  p.declare_range("gamma", 0.5, 0.0, 0.999, "discount factor");
  p.declare_range("iterations", int64_t{100}, 1, 100000, "NPG iterations T");
  p.declare_range("samples", int64_t{8}, 2, 10000000, "samples per iteration N");
  p.declare_range("reward_noise", 0.0, 0.0, 100.0, "reward noise std");
  p.declare_range("sweeps", int64_t{0}, 0, 1000, "coordinate-descent sweeps (0: identity only)");
  p.declare_range("seed", int64_t{0}, 0, 1e15, "sampling seed");
  p.declare_range("mdp_seed", int64_t{100}, 0, 1e15, "MDP generator seed");
  p.declare_range("seeds", int64_t{1}, 1, 1000, "MDP seeds to average over (> 1: means only)");
  p.declare_range("every", int64_t{10}, 1, 100000, "print every k-th iteration");
  p.declare("json", false, "print one JSON object instead of tables");
}

// "0.123,0.456" with `format` per value; "-" when empty.
std::string text_list(const std::vector<double>& v, const char* format) {
  std::string out;
  char buf[32];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, format, x);
    out += (out.empty() ? "" : ",") + std::string(buf);
  }
  return out.empty() ? "-" : out;
}

void print_table(const tab::RunResult& r, int every) {
  std::printf("%6s %10s %10s %-16s %9s %-18s %10s\n", "iter", "subopt", "avg", "alpha", "eps_td^",
              "eps_cd^", "E|f-Q^pi|");
  double sum = 0.0;
  for (size_t t = 0; t < r.iterations.size(); ++t) {
    const auto& it = r.iterations[t];
    sum += it.suboptimality;
    if ((t + 1) % every != 0 && t != 0 && t + 1 != r.iterations.size()) continue;
    std::printf("%6zu %10.5f %10.5f %-16s %9.4f %-18s %10.4f\n", t + 1, it.suboptimality,
                sum / (t + 1), text_list(it.alpha, "%.3f").c_str(), it.td_error_estimate,
                text_list(it.cd_error_estimate, "%.4f").c_str(), it.hybrid_error);
  }
  const auto& b = r.bound;
  std::printf(
      "average sub-optimality %.5f | bound (a)+(b) %.4f (%.1fx), (a)+(c) %.4f (%.1fx) | "
      "(a) %.4f, C %.3f, mu_min %.4f\n\n",
      r.average_suboptimality, b.via_value(), b.via_value() / r.average_suboptimality,
      b.via_bellman(), b.via_bellman() / r.average_suboptimality, b.learning_term, b.coverage,
      b.mu_min);
}

nlohmann::ordered_json run_json(const std::string& method, int64_t mdp_seed,
                                const tab::RunResult& r) {
  const auto& b = r.bound;
  nlohmann::ordered_json iterations = nlohmann::ordered_json::array();
  for (const auto& it : r.iterations) {
    iterations.push_back({{"suboptimality", it.suboptimality},
                          {"alpha", it.alpha},
                          {"td_error_estimate", it.td_error_estimate},
                          {"cd_error_estimate", it.cd_error_estimate},
                          {"td_error", it.td_error},
                          {"cd_error", it.cd_error},
                          {"hybrid_error", it.hybrid_error}});
  }
  return {{"method", method},
          {"mdp_seed", mdp_seed},
          {"average_suboptimality", r.average_suboptimality},
          {"bound",
           {{"learning_term", b.learning_term},
            {"value_term", b.value_term},
            {"bellman_term", b.bellman_term},
            {"coverage", b.coverage},
            {"mu_min", b.mu_min}}},
          {"iterations", iterations}};
}

// The target of MDP seed `mdp_seed` and a source critic of each kind derived from it.
std::pair<tab::FiniteMdp, std::vector<tab::SourceCritic>> make_problem(
    const qm::Parameters& params, const std::vector<std::string>& kinds, int64_t mdp_seed) {
  const int S = static_cast<int>(params.get<int64_t>("states"));
  const int A = static_cast<int>(params.get<int64_t>("actions"));
  try {
    auto target = tab::random_mdp(S, A, static_cast<int>(params.get<int64_t>("branching")),
                                  params.get<double>("gamma"), mdp_seed);
    std::vector<tab::SourceCritic> sources;
    for (size_t i = 0; i < kinds.size(); ++i) {
      tab::SourceCritic src;
      src.q = tab::optimal_q(tab::make_mdp_pair(target, kinds[i], mdp_seed + 1 + i).source);
      src.num_states = S;
      src.num_actions = A;
      src.candidates = {tab::DomainMapping::identity(S, A)};
      src.sweeps = static_cast<int>(params.get<int64_t>("sweeps"));
      sources.push_back(std::move(src));
    }
    return {std::move(target), std::move(sources)};
  } catch (const std::invalid_argument& e) {
    throw qm::ConfigError(e.what());
  }
}

std::vector<tab::Method> selected_methods(const std::string& method, size_t num_sources) {
  std::vector<tab::Method> methods;
  for (const std::string m : {"qnpg", "dqt", "qavatar"}) {
    if (method != "all" && method != m) continue;
    if (method == "all" && m == "dqt" && num_sources != 1) continue;
    if (method == "all" && m != "qnpg" && num_sources == 0) continue;
    methods.push_back(tab::parse_method(m));
  }
  return methods;
}

void print_mean(const std::string& name, const std::vector<tab::RunResult>& runs) {
  double sub = 0.0, value = 0.0, bellman = 0.0;
  std::vector<double> alpha;
  for (const auto& r : runs) {
    sub += r.average_suboptimality / runs.size();
    value += r.bound.via_value() / runs.size();
    bellman += r.bound.via_bellman() / runs.size();
    alpha.resize(r.iterations.front().alpha.size(), 0.0);
    for (const auto& it : r.iterations) {
      for (size_t i = 0; i < alpha.size(); ++i) {
        alpha[i] += it.alpha[i] / (runs.size() * r.iterations.size());
      }
    }
  }
  std::printf(
      "%-26s avg sub-optimality %.4f | mean alpha %s | bound (a)+(b) %.3f (%.1fx), "
      "(a)+(c) %.1f\n",
      name.c_str(), sub, text_list(alpha, "%.3f").c_str(), value, value / sub, bellman);
}

int run(int argc, const char* const* argv) {
  qm::Parameters params("tabular");
  declare_run(params);
  if (qavatar_bringup::parse_verb_args(params, kRunFlags, argc, argv)) {
    std::cout << kUsage << "\n" << qavatar_bringup::flags_help(kRunFlags) << "\n" << params.help();
    return 0;
  }
  const auto kinds = qm::split_list(params.get<std::string>("sources"));
  const int seeds = static_cast<int>(params.get<int64_t>("seeds"));
  const int64_t mdp_seed = params.get<int64_t>("mdp_seed");
  const auto methods = selected_methods(params.get<std::string>("method"), kinds.size());
  tab::RunConfig config;
  config.alpha_rule = tab::parse_alpha_rule(params.get<std::string>("alpha"));
  config.iterations = static_cast<int>(params.get<int64_t>("iterations"));
  config.samples_per_iteration = static_cast<int>(params.get<int64_t>("samples"));
  config.reward_noise = params.get<double>("reward_noise");
  const bool json = params.get<bool>("json");
  if (!json) {
    std::printf(
        "target: random MDP, S %lld, A %lld, %lld successors per pair (flat Dirichlet), "
        "r ~ U[0,1], mu uniform, gamma %.3f, MDP seeds %lld..%lld; sources: %s (Q* of each); "
        "T %d, N %d (half held out for the errors), reward noise %.3g\n\n",
        static_cast<long long>(params.get<int64_t>("states")),
        static_cast<long long>(params.get<int64_t>("actions")),
        static_cast<long long>(params.get<int64_t>("branching")), params.get<double>("gamma"),
        static_cast<long long>(mdp_seed), static_cast<long long>(mdp_seed + seeds - 1),
        params.get<std::string>("sources").c_str(), config.iterations, config.samples_per_iteration,
        config.reward_noise);
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto method : methods) {
    config.method = method;
    std::string name = tab::to_string(method);
    if (method == tab::Method::kQAvatar)
      name += " (" + params.get<std::string>("alpha") + " alpha)";
    std::vector<tab::RunResult> runs;
    for (int k = 0; k < seeds; ++k) {
      const auto [target, sources] = make_problem(params, kinds, mdp_seed + k);
      config.seed = static_cast<uint64_t>(params.get<int64_t>("seed") + k);
      try {
        runs.push_back(tab::run_npg(
            target, method == tab::Method::kQNpg ? std::vector<tab::SourceCritic>{} : sources,
            config));
      } catch (const std::invalid_argument& e) {
        throw qm::ConfigError(e.what());
      }
      if (json) {
        out.push_back(run_json(tab::to_string(method), mdp_seed + k, runs.back()));
      } else if (seeds == 1) {
        std::printf("== %s\n", name.c_str());
        print_table(runs.back(), static_cast<int>(params.get<int64_t>("every")));
      }
    }
    if (!json && seeds > 1) print_mean(name, runs);
  }
  if (json) std::printf("%s\n", nlohmann::ordered_json{{"methods", out}}.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar tabular", [&] {
    const std::string sub = argc > 1 ? argv[1] : "";
    if (sub == "-h" || sub == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (sub == "toy") return toy(argc - 1, argv + 1);
    if (sub == "run") return run(argc - 1, argv + 1);
    throw qm::ConfigError(sub.empty() ? "a subcommand is required: toy | run"
                                      : "unknown subcommand '" + sub + "' (known: toy, run)");
  });
}
