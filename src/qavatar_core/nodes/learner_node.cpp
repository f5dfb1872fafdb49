// learner_node: trains the target policy from the transitions of one or more sim_nodes with
// any method of `qavatar transfer` (the same Sac, QAvatar and Trainer code), following the
// protocol of docs/node_graph.md:
//   - transitions are inserted in arrival order, each followed by the update that is due
//     (SAC's schedule: the update-to-data ratio of the in-process trainer), deduplicated and
//     gap-checked per (env_id, session) by sequence number and (episode, step);
//   - a lockstep sim gets credit for `learner.credit_window` transitions beyond what was
//     processed, so the sims are throttled and no data is dropped; with realtime sims the
//     learner inserts without updating while more than `learner.max_backlog` wait, and
//     reports the achieved ratio;
//   - weights are published (latched) when learning starts, every `learner.publish_every`
//     updates and before each evaluation; evaluations run on the evaluation sim of
//     `learner.eval_namespace` while training pauses, as in-process;
//   - admission (docs/node_graph.md, "Admission"): a sim's transitions are trained on only
//     after its EnvSpec on one of learner.namespaces named this task, robot and run (the run is
//     `out`) with the sizes of the first admitted sim; the feedback lists the admitted sims,
//     which is what a sim binds to before it sends. Everything else is counted per cause in
//     TrainingStatus (rejected_specs, not_admitted) and never counted as an environment step;
//   - feedback and status are published at least every second, during evaluations too;
//   - the run directory is the trainer's (progress.csv, checkpoints/, best/, final/); after
//     each checkpoint the sims hear what it holds and release it; `resume:=true` continues
//     from the newest checkpoint and the sims re-send what it lacks.
// Stops at train.total_steps, on SIGINT/SIGTERM (a checkpoint first, exit 0); exits 2 on bad
// parameters.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>

#include "policy_weights.hpp"
#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/io/run_directory.hpp"
#include "qavatar_core/io/state_list.hpp"
#include "qavatar_core/rl/evaluation.hpp"
#include "qavatar_core/rl/progress_line.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_core/rl/trainer.hpp"
#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/config_table.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/node_main.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_msgs/text.hpp"
#include "qavatar_msgs/topics.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

// What the learner knows of one sim process's transition stream.
struct Stream {
  uint64_t last_seq = 0;     // the newest seq inserted
  uint64_t resend_from = 0;  // a hole the sim was asked to re-send from (0: none open)
  std::chrono::steady_clock::time_point hole_since;  // when that hole was seen
  uint64_t checkpointed = 0;                         // a checkpoint holds everything up to here
  uint32_t episode = 0;                              // the episode of the last transition
  uint32_t next_step = 0;                            // the step expected next within it
  bool in_episode = false;   // false: the next transition starts an episode (step 0)
  qc::EpisodeRecord record;  // the episode under way (not checkpointed)
};
using StreamKey = std::pair<uint32_t, uint64_t>;  // (env_id, session)

namespace lp = qm::learner_protocol;

bool finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// The learner's own parameters (the training run's are training_run.hpp's).
struct LearnerConfig {
  std::string task = "door", robot = "ur5e";
  std::string out;
  bool resume_if_present = false;
  std::string qos_profiles_file;
  std::vector<std::string> namespaces{"ur5e"};
  std::string eval_namespace;
  int64_t obs_dim = 0, act_dim = 0;  // 0: those of the first admitted sim
  double eval_timeout_s = 600.0;
  double all_sims_wait_s = 30.0;
  int64_t credit_window = lp::kDefaultCreditWindow;
  int64_t publish_every = 1;
  int64_t max_backlog = 10000;
};

const qm::ConfigTable<LearnerConfig>& learner_table() {
  using C = LearnerConfig;
  static const auto table =
      qm::ConfigTable<C>("learner config")
          .text("task", &C::task, "task the sims must run: door | wipe")
          .text("robot", &C::robot, "robot the sims must run")
          .text("out", &C::out, "run directory", false)
          .flag("resume_if_present", &C::resume_if_present,
                "resume when the run directory has a checkpoint, else start the run (a learner "
                "the launcher respawns after a crash)")
          .text("qos_profiles_file", &C::qos_profiles_file, "Fast DDS XML profiles file", false)
          .strings("learner.namespaces", &C::namespaces,
                   "namespaces of the training sims (/<ns>/transition, /<ns>/env_spec)")
          .text("learner.eval_namespace", &C::eval_namespace,
                "namespace of the evaluation sim (empty: no evaluations)", false)
          .range("learner.obs_dim", &C::obs_dim, 0, 65536,
                 "observation size the sims must have (0: that of the first admitted sim)")
          .range("learner.act_dim", &C::act_dim, 0, 32768,
                 "action size the sims must have (0: that of the first admitted sim)")
          .range("learner.eval_timeout_s", &C::eval_timeout_s, 1.0, 1e6,
                 "an evaluation not complete after this long is abandoned and training goes on "
                 "(a real arm's 5 episodes of 1000 steps at 20 Hz take 250 s)")
          .range("learner.all_sims_wait_s", &C::all_sims_wait_s, 0.0, 1e6,
                 "before the first step, how long to wait for a sim on every namespace once one "
                 "is admitted (then training starts with those admitted)")
          .range("learner.credit_window", &C::credit_window, 1, 1e9,
                 "transitions a lockstep sim may run ahead of the learner")
          // 1: the policy node acts with the newest actor, as SAC in-process does. Measured
          // (bench policy_roundtrip): a publication of the Door actor costs the learner ~0.5 ms,
          // about 1 % of a QAvatar update here.
          .range("learner.publish_every", &C::publish_every, 1, 1e9,
                 "updates between policy weight publications")
          .range("learner.max_backlog", &C::max_backlog, 1, 1e9,
                 "waiting transitions beyond which updates are skipped (realtime sims)");
  return table;
}

class LearnerNode {
 public:
  LearnerNode(qm::ShutdownSignal& shutdown, const qm::Parameters& p, const LearnerConfig& c,
              int argc, char** argv)
      : shutdown_(shutdown),
        params_(p),
        argc_(argc),
        argv_(argv),
        task_(c.task),
        robot_(c.robot),
        out_(c.out),
        resume_(p.get<bool>("resume") ||
                (c.resume_if_present && std::filesystem::exists(c.out + "/checkpoints/latest"))),
        window_(static_cast<uint64_t>(c.credit_window)),
        publish_every_(c.publish_every),
        max_backlog_(static_cast<size_t>(c.max_backlog)),
        eval_ns_(c.eval_namespace),
        eval_timeout_(c.eval_timeout_s),
        all_sims_wait_(c.all_sims_wait_s),
        expected_obs_(static_cast<uint32_t>(c.obs_dim)),
        expected_act_(static_cast<uint32_t>(c.act_dim)),
        session_(lp::random_session()) {
    run_config_ = qc::training_run_config_from_parameters(p);
    run_config_.resume = resume_;
    run_config_.flags = {"-p resume:=true", "-p out:=DIR", "-p source:=DIR"};
    qc::validate(run_config_);  // before any DDS entity
    namespaces_ = c.namespaces;
    using qm::topics::Topic, qm::topics::name, qm::topics::qos;
    for (const auto& ns : namespaces_) qm::dds_topic_name(name(Topic::kTransition, ns));
    if (!eval_ns_.empty()) qm::dds_topic_name(name(Topic::kEpisode, eval_ns_));

    node_ = std::make_unique<qm::Node>("learner_node", qm::NodeOptions{-1, c.qos_profiles_file});
    weights_pub_ = node_->create_publisher<qm::msg::PolicyWeights>(name(Topic::kPolicyWeights),
                                                                   qos(Topic::kPolicyWeights));
    feedback_pub_ = node_->create_publisher<qm::msg::LearnerFeedback>(name(Topic::kLearnerFeedback),
                                                                      qos(Topic::kLearnerFeedback));
    status_pub_ = node_->create_publisher<qm::msg::TrainingStatus>(name(Topic::kTrainingStatus),
                                                                   qos(Topic::kTrainingStatus));
    admitted_.resize(namespaces_.size());
    sims_seen_.assign(namespaces_.size(), false);
    for (size_t i = 0; i < namespaces_.size(); ++i) {
      const std::string& ns = namespaces_[i];
      transition_subs_.push_back(node_->create_subscription<qm::msg::Transition>(
          // Keep all on the reader: what the writer's stream holds is never refused here.
          name(Topic::kTransition, ns), qm::Qos::reliable_keep_all(),
          [this, i](const qm::msg::Transition& t) { on_transition(t, i); }));
      spec_subs_.push_back(node_->create_subscription<qm::msg::EnvSpec>(
          name(Topic::kEnvSpec, ns), qos(Topic::kEnvSpec),
          [this, i](const qm::msg::EnvSpec& s) { on_spec(s, i); }));
    }
    if (!eval_ns_.empty()) {
      spec_subs_.push_back(node_->create_subscription<qm::msg::EnvSpec>(
          name(Topic::kEnvSpec, eval_ns_), qos(Topic::kEnvSpec),
          [this](const qm::msg::EnvSpec& s) { on_eval_spec(s); }));
      eval_sub_ = node_->create_subscription<qm::msg::EpisodeSummary>(
          name(Topic::kEpisode, eval_ns_), qos(Topic::kEpisode),
          [this](const qm::msg::EpisodeSummary& e) {
            std::lock_guard<std::mutex> lock(inbox_mutex_);
            if (e.evaluation() && e.policy_version() == eval_version_ && eval_version_ != 0) {
              eval_.returns.push_back(e.episode_return());
              eval_.lengths.push_back(static_cast<int>(e.length()));
              eval_.successes.push_back(e.success());
            }
            inbox_wake_.notify_one();
          });
    }
  }

  // The listener threads touch members declared after the subscriptions (the inbox, the
  // admissions): stop them first, before those are destroyed.
  ~LearnerNode() {
    transition_subs_.clear();
    spec_subs_.clear();
    eval_sub_.reset();
  }
  LearnerNode(const LearnerNode&) = delete;
  LearnerNode& operator=(const LearnerNode&) = delete;

  int run() {
    const std::optional<qm::msg::EnvSpec> first = wait_for_sims();
    if (!first) return qm::kExitSuccess;
    const qm::msg::EnvSpec spec = *first;
    setup(spec);
    publish_feedback();
    train();
    trainer_->end();
    mark_checkpointed();
    publish_feedback();
    phase_ = "done";
    publish_status();
    feedback_pub_->wait_for_acknowledgments(2s);
    line_->finish();
    std::cout << "learner_node stats steps=" << sac_->env_steps()
              << " updates=" << sac_->n_updates() << " inserted=" << inserted_
              << " duplicates=" << duplicates_ << " gaps=" << gaps_
              << " holes_repaired=" << holes_repaired_ << " out_of_order=" << out_of_order_
              << " rejected=" << rejected_ << " not_admitted=" << not_admitted_.load()
              << " rejected_specs=" << rejected_specs_.load()
              << " evaluations_abandoned=" << evaluations_abandoned_
              << " lag_skipped_updates=" << lag_skipped_ << " policy_version=" << version_
              << " evaluations=" << evaluations_ << " received=" << received_.load()
              << " buffer=" << sac_->replay_buffer().size() << " sims_lost=" << sims_lost_.size()
              << " update_ratio_ppm=" << static_cast<uint64_t>(std::llround(update_ratio() * 1e6));
    for (const auto& [env, n] : inserted_per_env_) std::cout << " inserted_env" << env << "=" << n;
    std::cout << std::endl;
    log().info(shutdown_.requested() ? "stopped" : "done", " at step ", sac_->env_steps(),
               "; checkpoint in ", out_, "/checkpoints",
               shutdown_.requested() ? ", continue with -p resume:=true" : "");
    // The evaluation summary: the last evaluation and the best (its model is in best/).
    const qc::TrainingProgress& p = trainer_->last_progress();
    if (p.has_eval) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "evaluation summary: last %.1f ± %.1f at step %lld; best %.1f (model and "
                    "figures in %s/best)",
                    p.last_eval_mean, p.last_eval_std, static_cast<long long>(p.last_eval_step),
                    p.best_eval_mean, out_.c_str());
      log().info(buf);
    }
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }

  // Before the first step: a sim admitted on every namespace, or on at least one once
  // learner.all_sims_wait_s has passed (a run listing several sims starts with all of them,
  // so that the first one's data do not fill the early buffer alone; a sim that never comes
  // does not hold the run forever). Empty on shutdown.
  std::optional<qm::msg::EnvSpec> wait_for_sims() {
    log().info("waiting for a sim on each of ", namespaces_.size(), " namespace(s) (/",
               namespaces_.front(), "/env_spec", namespaces_.size() > 1 ? ", ..." : "", "; ",
               run_config_.method.method, " on ", task_, "/", robot_, ", run directory ", out_,
               ")");
    const auto since = std::chrono::steady_clock::now();
    auto waited = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
    };
    std::unique_lock<std::mutex> lock(inbox_mutex_);
    auto missing = [&] {
      std::string names;
      for (size_t i = 0; i < namespaces_.size(); ++i)
        if (admitted_[i].empty()) names += (names.empty() ? "/" : ", /") + namespaces_[i];
      return names;
    };
    while (!shutdown_.requested()) {
      const std::string absent = missing();
      if (train_spec_ && (absent.empty() || waited() >= all_sims_wait_)) {
        if (!absent.empty())
          log().warn("starting without a sim on ", absent, " (none admitted after ", all_sims_wait_,
                     " s; it may join later)");
        return train_spec_;
      }
      inbox_wake_.wait_for(lock, 100ms);
    }
    return std::nullopt;
  }

  // DDS listener thread: the evaluation sim's spec (it only has to exist).
  void on_eval_spec(const qm::msg::EnvSpec& s) {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    if (s.role() == "evaluation") eval_sim_seen_ = true;
    inbox_wake_.notify_one();
  }

  // DDS listener thread: a training sim's spec on namespace `ns`. Admitted when it is for this
  // task, robot and run and has the sizes of the first admitted sim (which sizes the
  // networks); refused and counted otherwise, never adopted.
  void on_spec(const qm::msg::EnvSpec& s, size_t ns) {
    if (s.role() != "train") return;  // an evaluation sim on a training namespace: not ours
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    std::string why = spec_problem(s);
    if (why.empty() && (s.task() != task_ || s.robot() != robot_)) {
      why =
          "it runs " + s.task() + "/" + s.robot() + ", this learner trains " + task_ + "/" + robot_;
    }
    if (why.empty() && s.run() != out_)
      why = "its run is '" + s.run() + "', this learner's is '" + out_ + "'";
    if (why.empty() && s.session() == 0) why = "no session";
    // The sizes it must have: the configured ones, else those of the first admitted sim.
    const bool configured = expected_obs_ != 0 || expected_act_ != 0;
    const uint32_t want_obs = expected_obs_ != 0 ? expected_obs_
                              : train_spec_      ? train_spec_->obs_dim()
                                                 : 0;
    const uint32_t want_act = expected_act_ != 0 ? expected_act_
                              : train_spec_      ? train_spec_->act_dim()
                                                 : 0;
    if (why.empty() && ((want_obs != 0 && s.obs_dim() != want_obs) ||
                        (want_act != 0 && s.act_dim() != want_act))) {
      why = "obs/act " + std::to_string(s.obs_dim()) + "/" + std::to_string(s.act_dim()) +
            (configured ? ", this learner is configured for " : ", the admitted sims have ") +
            std::to_string(want_obs) + "/" + std::to_string(want_act);
    }
    if (!why.empty()) {
      ++rejected_specs_;
      log().warn_throttled(spec_throttle_, "rejected an env spec of env ", s.env_id(), " on /",
                           namespaces_[ns], " (", why, "; ", rejected_specs_.load(), " rejected)");
      inbox_wake_.notify_one();
      return;
    }
    auto& sessions = admitted_[ns];
    const StreamKey key{s.env_id(), s.session()};
    if (std::find(sessions.begin(), sessions.end(), key) == sessions.end()) {
      sessions.push_back(key);
      if (sessions.size() > lp::kMaxSessionsPerNamespace) sessions.erase(sessions.begin());
      log().info("admitted env ", s.env_id(), " (session ", s.session(), ") on /", namespaces_[ns]);
    }
    if (!train_spec_) train_spec_ = s;
    inbox_wake_.notify_one();
  }

  // DDS listener thread: a transition on namespace `ns` enters the inbox only from a sim
  // admitted there, so that no peer can fill the inbox or the replay buffer with its own.
  void on_transition(const qm::msg::Transition& t, size_t ns) {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    ++received_;
    const auto& sessions = admitted_[ns];
    if (std::find(sessions.begin(), sessions.end(), StreamKey{t.env_id(), t.session()}) ==
        sessions.end()) {
      ++not_admitted_;
      log().warn_throttled(admit_throttle_, "ignored a transition of env ", t.env_id(), " session ",
                           t.session(), " on /", namespaces_[ns],
                           " (not admitted: no env spec of this run for it; ", not_admitted_.load(),
                           " so far)");
      return;
    }
    ++admitted_received_;
    inbox_.push_back(t);
    inbox_wake_.notify_one();
  }

  // Why the sizes of a train spec cannot be trained on ("" when they can): obs_dim and
  // 2 * act_dim are the actor's input and output widths, bounded as from_message bounds them.
  static std::string spec_problem(const qm::msg::EnvSpec& s) {
    if (s.obs_dim() == 0 || s.obs_dim() > qc::kMaxLayerWidth) {
      return "obs_dim " + std::to_string(s.obs_dim()) + ", expected 1.." +
             std::to_string(qc::kMaxLayerWidth);
    }
    if (s.act_dim() == 0 || s.act_dim() > qc::kMaxLayerWidth / 2) {
      return "act_dim " + std::to_string(s.act_dim()) + ", expected 1.." +
             std::to_string(qc::kMaxLayerWidth / 2);
    }
    if (!(s.gamma() > 0 && s.gamma() < 1)) return "gamma " + std::to_string(s.gamma());
    return "";
  }

  void setup(const qm::msg::EnvSpec& spec) {
    qc::set_compute_threads(static_cast<int>(params_.get<int64_t>("threads")));
    std::cerr << "learner_node: blas: " << qc::blas_backend() << " (" << qc::blas_library_path()
              << ")\n";
    const qc::SacDims dims{spec.obs_dim(), spec.act_dim(), spec.gamma(),
                           spec.task(),    spec.robot(),   static_cast<int>(spec.task_version())};
    run_ = std::make_unique<qc::TrainingRun>(run_config_, dims);
    sac_ = &run_->sac();
    trainer_ = &run_->trainer();
    trainer_->set_extra_state([this](qc::StateList& l) { add_stream_state(l); });
    if (run_->resume_if_requested()) {
      mark_checkpointed();
      log().info("resumed ", out_, " at step ", sac_->env_steps(), ", replay buffer ",
                 sac_->replay_buffer().size(), " transitions, ", streams_.size(),
                 " sim stream(s) known");
      if (sac_->env_steps() >= run_config_.sac.learning_starts) publish_weights();
    }
    qc::record_run(out_, params_.to_yaml(), argc_, argv_);
    trainer_->begin();
    line_ = std::make_unique<qc::ProgressLine>([this](const qc::TrainingProgress& p) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "  ratio %.3f", update_ratio());
      return run_->method().progress_text(p.metrics) + buf;
    });
    log().info(
        run_config_.method.method, " on ", spec.task(), "/", spec.robot(), " (obs ", spec.obs_dim(),
        ", act ", spec.act_dim(), "), ", run_config_.trainer.total_steps, " steps, seed ",
        run_config_.seed, ", sims on ", namespaces_.size(), " namespace(s)",
        eval_ns_.empty() ? std::string(", no evaluation sim") : ", evaluation on /" + eval_ns_);
  }

  // The per-sim sequence state in each checkpoint: what it holds of each stream.
  void add_stream_state(qc::StateList& l) {
    l.add(
        "learner.streams",
        [this](qc::ByteWriter& w) {
          w.put<uint64_t>(streams_.size());
          for (const auto& [key, s] : streams_) {
            w.put<uint32_t>(key.first);
            w.put<uint64_t>(key.second);
            w.put<uint64_t>(s.last_seq);
            w.put<uint32_t>(s.episode);
            w.put<uint32_t>(s.next_step);
            w.put<uint8_t>(s.in_episode ? 1 : 0);
          }
        },
        [this](qc::ByteReader& r) -> std::function<void()> {
          const auto n = r.get<uint64_t>();
          if (n > 1000000) throw qc::CheckpointError("learner.streams: " + std::to_string(n));
          std::map<StreamKey, Stream> staged;
          for (uint64_t i = 0; i < n; ++i) {
            const auto env = r.get<uint32_t>();
            const auto session = r.get<uint64_t>();
            Stream s;
            s.last_seq = r.get<uint64_t>();
            s.episode = r.get<uint32_t>();
            s.next_step = r.get<uint32_t>();
            s.in_episode = r.get<uint8_t>() != 0;
            staged[{env, session}] = s;
          }
          return [this, staged] { streams_ = staged; };
        });
    l.values("learner.counters", &inserted_, &duplicates_, &gaps_, &rejected_, &lag_skipped_,
             &version_);
  }

  // Why `t` cannot be inserted ("" when it can).
  std::string problem(const qm::msg::Transition& t) const {
    const auto& d = sac_->dims();
    if (t.obs().size() != static_cast<size_t>(d.obs_dim) ||
        t.next_obs().size() != static_cast<size_t>(d.obs_dim)) {
      return "obs sizes " + std::to_string(t.obs().size()) + "/" +
             std::to_string(t.next_obs().size()) + ", expected " + std::to_string(d.obs_dim);
    }
    if (t.action().size() != static_cast<size_t>(d.act_dim)) {
      return "action size " + std::to_string(t.action().size()) + ", expected " +
             std::to_string(d.act_dim);
    }
    if (!finite(t.obs()) || !finite(t.next_obs()) || !finite(t.action()) ||
        !std::isfinite(t.reward())) {
      return "non-finite values";
    }
    if (t.session() == 0 || t.seq() == 0) return "no session or sequence number";
    return "";
  }

  void train() {
    auto last_status = Clock::now();
    auto last_progress = Clock::now() - 1h;
    while (!shutdown_.requested() && sac_->env_steps() < run_config_.trainer.total_steps) {
      std::optional<qm::msg::Transition> t;
      size_t backlog = 0;
      {
        std::unique_lock<std::mutex> lock(inbox_mutex_);
        inbox_wake_.wait_for(lock, 50ms, [this] { return !inbox_.empty(); });
        if (!inbox_.empty()) {
          t = std::move(inbox_.front());
          inbox_.pop_front();
        }
        backlog = inbox_.size();
      }
      const auto now = Clock::now();
      if (now - last_status >= lp::kHeartbeat) {  // the heartbeat the sims check their binding by
        publish_status();
        publish_feedback();
        last_status = now;
      }
      if (now - last_progress >= 2s) {
        line_->report(trainer_->last_progress());
        last_progress = now;
      }
      if (t) step(*t, backlog);
    }
    line_->report(trainer_->last_progress());
  }

  void step(const qm::msg::Transition& t, size_t backlog) {
    const std::string why = problem(t);
    if (!why.empty()) {
      ++rejected_;
      log().warn_throttled(reject_throttle_, "rejected a transition of env ", t.env_id(), " (", why,
                           "; ", rejected_, " rejected)");
      return;
    }
    Stream& s = streams_[{t.env_id(), t.session()}];
    if (t.seq() <= s.last_seq) {  // re-sent after a restart: the buffer has it already
      ++duplicates_;
      return;
    }
    if (t.seq() > s.last_seq + 1 && wait_for_hole(s, t)) return;
    if (t.seq() == s.last_seq + 1 && s.resend_from != 0) {
      s.resend_from = 0;
      ++holes_repaired_;
    }
    const bool seq_gap = t.seq() != s.last_seq + 1;
    const bool id_gap =
        s.in_episode ? (t.episode() != s.episode || t.step() != s.next_step) : t.step() != 0;
    if (seq_gap || id_gap) {
      ++gaps_;
      log().warn_throttled(gap_throttle_, "env ", t.env_id(), ": transition seq ", t.seq(),
                           " (episode ", t.episode(), " step ", t.step(), ") after seq ",
                           s.last_seq, " (episode ", s.episode, " step ", s.next_step,
                           " expected): ", gaps_, " gap(s)");
    }
    s.last_seq = t.seq();
    s.episode = t.episode();
    s.next_step = t.step() + 1;
    if (t.step() == 0) {
      trainer_->record_episode_start();
      s.record = qc::EpisodeRecord{};
    }
    const bool done = t.terminated() || t.truncated();
    s.in_episode = !done;
    s.record.ret += t.reward();
    ++s.record.length;
    s.record.success = s.record.success || t.success();

    sac_->observe({std::vector<double>(t.obs().begin(), t.obs().end()),
                   std::vector<double>(t.action().begin(), t.action().end()), t.reward(),
                   std::vector<double>(t.next_obs().begin(), t.next_obs().end()), t.terminated(),
                   t.truncated()});
    ++inserted_;
    ++inserted_per_env_[t.env_id()];
    // SAC acts with its actor from learning_starts on: the policy node needs it from now.
    if (version_ == 0 && sac_->env_steps() >= run_config_.sac.learning_starts) publish_weights();
    qc::Metrics metrics;
    if (backlog > max_backlog_) {
      ++lag_skipped_;  // realtime sims outrun the learner: keep the data, skip the update
      log().warn_throttled(lag_throttle_, backlog,
                           " transitions wait: inserting without updating (", lag_skipped_,
                           " updates skipped so far)");
    } else {
      metrics = sac_->update();
    }
    if (!metrics.empty()) last_metrics_ = metrics;
    if (!metrics.empty() && ++updates_since_publish_ >= publish_every_) publish_weights();
    if (trainer_->record_step(metrics, done ? &s.record : nullptr)) evaluate();
    if (trainer_->finish_step()) mark_checkpointed();
    if (s.last_seq >= granted_[{t.env_id(), t.session()}] + window_ / 2 ||
        trainer_->steps() % 64 == 0)
      publish_feedback();
  }

  // A transition after a hole in its stream (the sim's writer keeps only its newest samples,
  // so that no reader that never takes can block it: one that the transport lost cannot be
  // repeated by DDS). While the hole is open the transition is dropped (it comes again) and
  // the feedback asks the sim to re-send from the hole; after lp::kHoleTimeout without it
  // (a sim that no longer has it) the hole is accepted as a gap. Returns whether to drop
  // (counted as out_of_order).
  bool wait_for_hole(Stream& s, const qm::msg::Transition& t) {
    const auto now = Clock::now();
    if (s.resend_from != s.last_seq + 1) {
      s.resend_from = s.last_seq + 1;
      s.hole_since = now;
      log().warn_throttled(hole_throttle_, "env ", t.env_id(), ": transition seq ", t.seq(),
                           " after seq ", s.last_seq, ": asking the sim to re-send from ",
                           s.resend_from);
      ++out_of_order_;
      publish_feedback();
      return true;
    }
    if (now - s.hole_since < lp::kHoleTimeout) {
      ++out_of_order_;
      return true;
    }
    s.resend_from = 0;  // not re-sent in time: counted as a gap below
    return false;
  }

  void evaluate() {
    if (eval_ns_.empty()) {
      if (!eval_warned_) log().warn("no learner.eval_namespace: evaluations are skipped");
      eval_warned_ = true;
      return;
    }
    publish_weights();
    const int episodes = static_cast<int>(run_config_.trainer.eval_episodes);
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      eval_ = qc::EvaluationResult{};
      eval_version_ = version_;
    }
    ++eval_request_;
    eval_seeds_.clear();
    for (int i = 0; i < episodes; ++i) {
      eval_seeds_.push_back(
          qc::episode_seed(run_config_.trainer.seed, trainer_->evaluation_stream(), i));
    }
    paused_ = true;  // no credit while evaluating: training waits, as in-process
    phase_ = "evaluating";
    publish_feedback();
    const auto start = Clock::now();
    auto last_status = start;
    qc::EvaluationResult result;
    bool complete = false;
    while (!shutdown_.requested()) {
      if (Clock::now() - last_status >=
          lp::kHeartbeat) {  // heartbeat and status go on while we wait
        publish_status();
        publish_feedback();
        last_status = Clock::now();
      }
      std::unique_lock<std::mutex> lock(inbox_mutex_);
      inbox_wake_.wait_for(lock, 100ms);
      if (static_cast<int>(eval_.returns.size()) >= episodes) {
        result = eval_;
        complete = true;
        break;
      }
      if (Clock::now() - start > eval_timeout_) {
        ++evaluations_abandoned_;
        log().warn("evaluation at step ", sac_->env_steps(), ": ", eval_.returns.size(), " of ",
                   episodes, " episodes after ", eval_timeout_.count(),
                   " s: abandoned, training goes on (", evaluations_abandoned_, " abandoned)");
        break;
      }
      if (!eval_sim_seen_ && Clock::now() - start > 10s) {
        log().warn("no evaluation sim on /", eval_ns_, " after 10 s: evaluation at step ",
                   sac_->env_steps(), " skipped");
        break;
      }
      if (Clock::now() - start > 30s) {
        log().warn_throttled(
            eval_throttle_, "evaluation at step ", sac_->env_steps(), ": ", eval_.returns.size(),
            " of ", episodes, " episodes after ",
            static_cast<int>(std::chrono::duration<double>(Clock::now() - start).count()), " s");
      }
    }
    paused_ = false;
    phase_ = "training";
    publish_feedback();
    if (!complete) return;
    ++evaluations_;
    trainer_->record_evaluation(result);
    log().info("evaluation at step ", sac_->env_steps(), " (policy version ", version_,
               "): ", result.mean_return(), " ± ", result.std_return(), ", success ",
               result.success_rate());
  }

  void publish_weights() {
    weights_pub_->publish(qc::to_message(sac_->export_actor(), ++version_));
    updates_since_publish_ = 0;
  }

  void mark_checkpointed() {
    for (auto& [key, s] : streams_) s.checkpointed = s.last_seq;
  }

  void publish_feedback() {
    qm::msg::LearnerFeedback f;
    f.stamp(qm::now_stamp());
    f.learner_session(session_);
    f.run(out_);
    std::vector<uint32_t> envs;
    std::vector<uint64_t> sessions, credit, held, resend;
    std::vector<StreamKey> admitted;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      for (const auto& ns : admitted_) admitted.insert(admitted.end(), ns.begin(), ns.end());
    }
    for (const StreamKey& key : admitted) {
      Stream& s = streams_[key];  // a sim admitted but not heard from yet starts at seq 0
      envs.push_back(key.first);
      sessions.push_back(key.second);
      const uint64_t c = paused_ ? s.last_seq : s.last_seq + window_;
      credit.push_back(c);
      held.push_back(s.checkpointed);
      resend.push_back(s.resend_from);
      granted_[key] = s.last_seq;
    }
    f.env_ids(envs);
    f.sessions(sessions);
    f.credit_through(credit);
    f.checkpointed_through(held);
    f.resend_from(resend);
    f.policy_version(version_);
    f.eval_request(eval_request_);
    f.eval_policy_version(eval_version_);
    f.eval_seeds(eval_seeds_);
    feedback_pub_->publish(f);
  }

  double update_ratio() const {
    const int64_t after = sac_->env_steps() - run_config_.sac.learning_starts;
    return after > 0 ? static_cast<double>(sac_->n_updates()) / static_cast<double>(after) : 0.0;
  }

  // Which training namespaces have a sim (a matched transition writer) now. A sim that leaves —
  // its process ended, or its host silent for the lease it announced (QAVATAR_DDS_LEASE_S) — is
  // said once and listed in TrainingStatus.sims_lost until one is back; training goes on with
  // the others (lockstep credit is per sim).
  void watch_sims() {
    sims_live_ = 0;
    for (const auto& sub : transition_subs_) sims_live_ += sub->matched() > 0 ? 1 : 0;
    for (size_t i = 0; i < namespaces_.size(); ++i) {
      const bool present = transition_subs_[i]->matched() > 0;
      const std::string& ns = namespaces_[i];
      if (present && sims_lost_.erase(ns) > 0) log().info("a sim on /", ns, " is back");
      if (!present && sims_seen_[i] && sims_lost_.insert(ns).second) {
        log().warn("lost the sim on /", ns,
                   ": its transition writer is gone (the process ended, or its host was silent "
                   "for its lease); training goes on with ",
                   sims_live_, " other sim(s)");
      }
      if (present) sims_seen_[i] = true;
    }
  }

  void publish_status() {
    watch_sims();
    if (!sac_) return;
    const qc::TrainingProgress& p = trainer_->last_progress();
    auto get = [&](const char* k, double fallback = 0.0) {
      auto it = last_metrics_.find(k);
      return it == last_metrics_.end() ? fallback : it->second;
    };
    qm::msg::TrainingStatus s;
    s.stamp(qm::now_stamp());
    s.env_steps(static_cast<uint64_t>(sac_->env_steps()));
    s.received(admitted_received_.load());
    s.updates(static_cast<uint64_t>(sac_->n_updates()));
    s.skipped_updates(static_cast<uint64_t>(sac_->n_skipped()));
    s.alpha(get("alpha"));
    s.eps_td(get("eps_td"));
    s.eps_cd(get("eps_cd"));
    s.actor_loss(get("actor_loss"));
    s.critic_loss(get("critic_loss"));
    s.mapping_loss(get("mapping_loss"));
    s.entropy_coef(sac_->entropy_coef());
    s.env_steps_per_s(p.steps_per_s);
    s.updates_per_s(p.steps_per_s * update_ratio());
    s.update_ratio(update_ratio());
    s.policy_version(version_);
    s.duplicates(duplicates_);
    s.gaps(gaps_);
    s.rejected(rejected_);
    s.not_admitted(not_admitted_);
    s.rejected_specs(rejected_specs_);
    s.phase(phase_);
    s.sims_live(sims_live_);
    s.sims_lost(std::vector<std::string>(sims_lost_.begin(), sims_lost_.end()));
    status_pub_->publish(s);
  }

  qm::ShutdownSignal& shutdown_;
  const qm::Parameters& params_;
  int argc_;
  char** argv_;
  const std::string task_, robot_, out_;
  const bool resume_;
  const uint64_t window_;
  const int64_t publish_every_;
  const size_t max_backlog_;
  const std::string eval_ns_;
  const std::chrono::duration<double> eval_timeout_;
  const double all_sims_wait_;                  // seconds
  const uint32_t expected_obs_, expected_act_;  // 0: the first admitted sim's
  const uint64_t session_;
  std::vector<std::string> namespaces_;
  qc::TrainingRunConfig run_config_;

  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qm::Publisher<qm::msg::PolicyWeights>> weights_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::LearnerFeedback>> feedback_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::TrainingStatus>> status_pub_;
  std::vector<std::unique_ptr<qm::Subscription<qm::msg::Transition>>> transition_subs_;
  std::vector<std::unique_ptr<qm::Subscription<qm::msg::EnvSpec>>> spec_subs_;
  std::unique_ptr<qm::Subscription<qm::msg::EpisodeSummary>> eval_sub_;

  // filled by DDS listener threads, guarded by inbox_mutex_
  std::mutex inbox_mutex_;
  std::condition_variable inbox_wake_;
  std::deque<qm::msg::Transition> inbox_;
  std::atomic<uint64_t> received_{0};           // transitions that arrived (inserted or not)
  std::atomic<uint64_t> admitted_received_{0};  // of those, from admitted sims (the inbox's)
  std::optional<qm::msg::EnvSpec> train_spec_;
  std::vector<std::vector<StreamKey>> admitted_;  // per namespace, oldest first
  std::atomic<uint64_t> rejected_specs_{0}, not_admitted_{0};
  bool eval_sim_seen_ = false;
  uint64_t eval_version_ = 0;  // the version evaluated by the request under way
  qc::EvaluationResult eval_;

  // the training thread's
  std::unique_ptr<qc::TrainingRun> run_;
  qc::Sac* sac_ = nullptr;          // run_'s
  qc::Trainer* trainer_ = nullptr;  // run_'s
  std::unique_ptr<qc::ProgressLine> line_;
  std::map<StreamKey, Stream> streams_;
  std::map<StreamKey, uint64_t> granted_;
  std::map<uint32_t, uint64_t>
      inserted_per_env_;  // this process  // last_seq when credit was last published
  qc::Metrics last_metrics_;
  uint64_t version_ = 0;
  int64_t updates_since_publish_ = 0;
  uint64_t inserted_ = 0, duplicates_ = 0, gaps_ = 0, rejected_ = 0, lag_skipped_ = 0;
  uint64_t holes_repaired_ = 0, out_of_order_ = 0;  // gap repair (wait_for_hole)
  uint64_t evaluations_ = 0, evaluations_abandoned_ = 0, eval_request_ = 0;
  std::string phase_ = "training";
  std::vector<bool> sims_seen_;      // per namespace: a sim was matched there once
  std::set<std::string> sims_lost_;  // namespaces whose sim left and is not back
  uint32_t sims_live_ = 0;           // namespaces with a sim matched, as watch_sims() saw
  std::vector<uint64_t> eval_seeds_;
  bool paused_ = false, eval_warned_ = false;
  qm::Throttle reject_throttle_{2.0}, gap_throttle_{2.0}, lag_throttle_{2.0}, eval_throttle_{30.0},
      spec_throttle_{2.0}, admit_throttle_{2.0}, hole_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::node_main(
      "learner_node", argc, argv,
      [](qm::Parameters& p) {
        learner_table().declare(p, "");
        qc::declare_training_run_parameters(p, true);
      },
      [&](qm::ShutdownSignal& shutdown, const qm::Parameters& p) {
        LearnerNode node(shutdown, p, learner_table().read(p, ""), argc, argv);
        return node.run();
      });
}
