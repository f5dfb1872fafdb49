#include "qavatar_msgs/introspection/message_types.hpp"

#include <sstream>

#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/serialization.hpp"

namespace qavatar_msgs::introspection {

// --- printers: one line per IDL field, in IDL order --------------------------------------------
// A field added to msg/<Type>.idl is one line in the function of that type; test_introspection
// (EveryIdlFieldIsPrintedInIdlOrder) fails until it is added.

void describe(FieldWriter& w, const msg::Time& m) {
  w.field("sec", m.sec());
  w.field("nanosec", m.nanosec());
}

void describe(FieldWriter& w, const msg::RobotState& m) {
  w.field("stamp", m.stamp());
  w.field("robot", m.robot());
  w.field("joint_names", m.joint_names());
  w.field("position", m.position());
  w.field("velocity", m.velocity());
  w.field("effort", m.effort());
  w.field("eef_position", m.eef_position());
  w.field("eef_orientation", m.eef_orientation());
  w.field("gripper", m.gripper());
}

void describe(FieldWriter& w, const msg::Observation& m) {
  w.field("stamp", m.stamp());
  w.field("env_id", m.env_id());
  w.field("session", m.session());
  w.field("episode", m.episode());
  w.field("step", m.step());
  w.field("values", m.values());
  w.field("evaluation", m.evaluation());
  w.field("min_policy_version", m.min_policy_version());
}

void describe(FieldWriter& w, const msg::Action& m) {
  w.field("stamp", m.stamp());
  w.field("env_id", m.env_id());
  w.field("episode", m.episode());
  w.field("step", m.step());
  w.field("values", m.values());
  w.field("policy_version", m.policy_version());
}

void describe(FieldWriter& w, const msg::Transition& m) {
  w.field("stamp", m.stamp());
  w.field("env_id", m.env_id());
  w.field("episode", m.episode());
  w.field("step", m.step());
  w.field("session", m.session());
  w.field("seq", m.seq());
  w.field("obs", m.obs());
  w.field("action", m.action());
  w.field("reward", m.reward());
  w.field("next_obs", m.next_obs());
  w.field("terminated", m.terminated());
  w.field("truncated", m.truncated());
  w.field("success", m.success());
}

void describe(FieldWriter& w, const msg::EpisodeSummary& m) {
  w.field("stamp", m.stamp());
  w.field("env_id", m.env_id());
  w.field("episode", m.episode());
  w.field("episode_return", m.episode_return());
  w.field("length", m.length());
  w.field("success", m.success());
  w.field("evaluation", m.evaluation());
  w.field("policy_version", m.policy_version());
}

void describe(FieldWriter& w, const msg::PolicyWeights& m) {
  w.field("stamp", m.stamp());
  w.field("version", m.version());
  w.field("architecture", m.architecture());
  w.field("layer_sizes", m.layer_sizes());
  w.field("values", m.values());
}

void describe(FieldWriter& w, const msg::TrainingStatus& m) {
  w.field("stamp", m.stamp());
  w.field("env_steps", m.env_steps());
  w.field("received", m.received());
  w.field("updates", m.updates());
  w.field("skipped_updates", m.skipped_updates());
  w.field("alpha", m.alpha());
  w.field("eps_td", m.eps_td());
  w.field("eps_cd", m.eps_cd());
  w.field("actor_loss", m.actor_loss());
  w.field("critic_loss", m.critic_loss());
  w.field("mapping_loss", m.mapping_loss());
  w.field("entropy_coef", m.entropy_coef());
  w.field("env_steps_per_s", m.env_steps_per_s());
  w.field("updates_per_s", m.updates_per_s());
  w.field("update_ratio", m.update_ratio());
  w.field("policy_version", m.policy_version());
  w.field("duplicates", m.duplicates());
  w.field("gaps", m.gaps());
  w.field("rejected", m.rejected());
  w.field("not_admitted", m.not_admitted());
  w.field("rejected_specs", m.rejected_specs());
  w.field("phase", m.phase());
  w.field("sims_live", m.sims_live());
  w.field("sims_lost", m.sims_lost());
}

void describe(FieldWriter& w, const msg::EnvSpec& m) {
  w.field("stamp", m.stamp());
  w.field("env_id", m.env_id());
  w.field("session", m.session());
  w.field("role", m.role());
  w.field("task", m.task());
  w.field("robot", m.robot());
  w.field("task_version", m.task_version());
  w.field("obs_dim", m.obs_dim());
  w.field("act_dim", m.act_dim());
  w.field("gamma", m.gamma());
  w.field("control_period_s", m.control_period_s());
  w.field("run", m.run());
}

void describe(FieldWriter& w, const msg::LearnerFeedback& m) {
  w.field("stamp", m.stamp());
  w.field("learner_session", m.learner_session());
  w.field("run", m.run());
  w.field("env_ids", m.env_ids());
  w.field("sessions", m.sessions());
  w.field("credit_through", m.credit_through());
  w.field("checkpointed_through", m.checkpointed_through());
  w.field("resend_from", m.resend_from());
  w.field("policy_version", m.policy_version());
  w.field("eval_request", m.eval_request());
  w.field("eval_policy_version", m.eval_policy_version());
  w.field("eval_seeds", m.eval_seeds());
}

namespace {

template <typename T>
class TypedSample final : public Sample {
 public:
  explicit TypedSample(const T& msg) : msg_(msg) {}
  void print(std::ostream& out, const PrintOptions& options) const override {
    FieldWriter w(out, options);
    describe(w, msg_);
  }

 private:
  const T& msg_;
};

template <typename T>
class TypedSubscription final : public AnySubscription {
 public:
  explicit TypedSubscription(std::unique_ptr<Subscription<T>> sub) : sub_(std::move(sub)) {}
  size_t matched() const override { return sub_->matched(); }
  ReaderStats stats() const override { return sub_->stats(); }

 private:
  std::unique_ptr<Subscription<T>> sub_;
};

template <typename T>
MessageType entry() {
  MessageType t;
  t.dds_name = TypeSupportOf<T>::kName;
  t.ros_name = ros_type_name(t.dds_name);
  t.type_hash = TypeSupportOf<T>::kTypeHash;
  t.subscribe = [](Node& node, const std::string& topic, const Qos& qos,
                   SampleCallback on_sample) -> std::unique_ptr<AnySubscription> {
    return std::make_unique<TypedSubscription<T>>(node.create_subscription<T>(
        topic, qos, [cb = std::move(on_sample)](const T& msg) { cb(TypedSample<T>(msg)); }));
  };
  t.print_payload = [](const std::vector<uint8_t>& payload, std::ostream& out,
                       const PrintOptions& options) {
    T msg;
    const DecodeStatus s = decode(payload.data(), payload.size(), &msg);
    if (s == DecodeStatus::kOk) TypedSample<T>(msg).print(out, options);
    return s;
  };
  t.default_payload = [] { return serialize(T()); };
  return t;
}

}  // namespace

// --- the table: a new message type is one entry here (and its printer above) --------------
const std::vector<MessageType>& message_types() {
  static const std::vector<MessageType> table = {
      entry<msg::Action>(),          entry<msg::EpisodeSummary>(), entry<msg::Observation>(),
      entry<msg::PolicyWeights>(),   entry<msg::RobotState>(),     entry<msg::Time>(),
      entry<msg::TrainingStatus>(),  entry<msg::Transition>(),     entry<msg::EnvSpec>(),
      entry<msg::LearnerFeedback>(),
  };
  return table;
}

const MessageType* find_message_type(const std::string& dds_name) {
  for (const auto& t : message_types()) {
    if (t.dds_name == dds_name) return &t;
  }
  return nullptr;
}

std::string ros_type_name(const std::string& dds_type_name) {
  // ROS 2's mangling: "<pkg>::msg::dds_::<Name>_" for "<pkg>/msg/<Name>".
  const std::string mid = "::msg::dds_::";
  const size_t pos = dds_type_name.find(mid);
  if (pos == std::string::npos || pos == 0 || dds_type_name.back() != '_' ||
      dds_type_name.size() <= pos + mid.size() + 1) {
    return dds_type_name;
  }
  const std::string name =
      dds_type_name.substr(pos + mid.size(), dds_type_name.size() - pos - mid.size() - 1);
  return dds_type_name.substr(0, pos) + "/msg/" + name;
}

}  // namespace qavatar_msgs::introspection
