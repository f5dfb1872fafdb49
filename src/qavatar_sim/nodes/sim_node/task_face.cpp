#include "task_face.hpp"

#include "qavatar_msgs/topics.hpp"

namespace qm = qavatar_msgs;

namespace qavatar_sim {

namespace {

std::vector<float> floats(const std::vector<double>& v) { return {v.begin(), v.end()}; }

}  // namespace

TaskFace::TaskFace(qm::Node& node, const std::string& ns, bool learner_protocol, uint32_t env_id,
                   uint64_t session)
    : env_id_(env_id), session_(session) {
  using qm::topics::Topic, qm::topics::name, qm::topics::qos;
  observation_ = node.create_publisher<qm::msg::Observation>(name(Topic::kObservation, ns),
                                                             qos(Topic::kObservation));
  transition_ = node.create_publisher<qm::msg::Transition>(
      name(Topic::kTransition, ns),
      learner_protocol ? qos(Topic::kTransition) : qm::Qos::reliable_keep_all());
  episode_ = node.create_publisher<qm::msg::EpisodeSummary>(name(Topic::kEpisode, ns),
                                                            qos(Topic::kEpisode));
  env_spec_ =
      node.create_publisher<qm::msg::EnvSpec>(name(Topic::kEnvSpec, ns), qos(Topic::kEnvSpec));
}

bool TaskFace::publish_observation(Ids ids, const std::vector<double>& obs, bool evaluation,
                                   uint64_t min_policy_version) {
  qm::msg::Observation o;
  o.session(session_);
  o.stamp(qm::now_stamp());
  o.env_id(env_id_);
  o.episode(ids.episode);
  o.step(ids.step);
  o.values(floats(obs));
  o.evaluation(evaluation);
  o.min_policy_version(min_policy_version);
  return observation_->publish(o);
}

qm::msg::Transition TaskFace::transition(Ids ids, uint64_t seq, const std::vector<double>& obs,
                                         const std::vector<double>& applied_action,
                                         const qavatar_core::StepResult& r) const {
  qm::msg::Transition t;
  t.stamp(qm::now_stamp());
  t.env_id(env_id_);
  t.episode(ids.episode);
  t.step(ids.step);
  t.session(session_);
  t.seq(seq);
  t.obs(floats(obs));
  t.action(floats(applied_action));
  t.reward(static_cast<float>(r.reward));
  t.next_obs(floats(r.observation));
  t.terminated(r.terminated);
  t.truncated(r.truncated);
  t.success(r.info.success);
  return t;
}

bool TaskFace::publish_episode(Ids ids, double episode_return, bool success, bool evaluation,
                               uint64_t policy_version) {
  qm::msg::EpisodeSummary e;
  e.stamp(qm::now_stamp());
  e.env_id(env_id_);
  e.episode(ids.episode);
  e.episode_return(episode_return);
  e.length(ids.step);
  e.success(success);
  e.evaluation(evaluation);
  e.policy_version(policy_version);
  return episode_->publish(e);
}

void TaskFace::publish_env_spec(const qavatar_core::EnvSpec& s, const std::string& role,
                                const std::string& run) {
  qm::msg::EnvSpec m;
  m.stamp(qm::now_stamp());
  m.env_id(env_id_);
  m.session(session_);
  m.role(role);
  m.task(s.task);
  m.robot(s.robot);
  m.task_version(static_cast<uint32_t>(s.task_version));
  m.obs_dim(static_cast<uint32_t>(s.observation_space.dim()));
  m.act_dim(static_cast<uint32_t>(s.action_space.dim()));
  m.gamma(s.gamma);
  m.control_period_s(s.control_period_s);
  m.run(run);
  env_spec_->publish(m);
}

std::vector<qm::WriterStats> TaskFace::writer_stats() const {
  return {observation_->stats(), transition_->stats(), episode_->stats()};
}

}  // namespace qavatar_sim
