// weights_node: publishes a trained actor as PolicyWeights (latched) for deployment without a
// learner: sim_node + policy_node (deploy) + this node run a trained policy from a run
// directory's best/ or final/ model. The weights stay available while it runs (latched
// samples live with their writer), so policy nodes that start or restart later get them.
#include <filesystem>
#include <iostream>

#include "policy_weights.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/node_main.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_msgs/topics.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  return qm::node_main(
      "weights_node", argc, argv,
      [](qm::Parameters& p) {
        p.declare("policy", std::string(),
                  "SAC checkpoint, or a directory holding sac.ckpt (e.g. runs/NAME/best)");
        p.declare_range("version", int64_t{1}, 1, 1e15, "PolicyWeights.version to publish");
        p.declare("qos_profiles_file", std::string(), "Fast DDS XML profiles file");
      },
      [&](qm::ShutdownSignal& shutdown, const qm::Parameters& p) {
        std::string path = p.get<std::string>("policy");
        if (path.empty()) throw qm::ConfigError("parameter 'policy' is empty");
        if (std::filesystem::is_directory(path)) path += "/sac.ckpt";
        if (!std::filesystem::exists(path))
          throw qm::ConfigError("policy '" + path + "' not found");
        const auto sac = qc::load_sac(path);
        qm::Node node("weights_node", qm::NodeOptions{-1, p.get<std::string>("qos_profiles_file")});
        auto pub = node.create_publisher<qm::msg::PolicyWeights>(
            qm::topics::name(qm::topics::Topic::kPolicyWeights),
            qm::topics::qos(qm::topics::Topic::kPolicyWeights));
        pub->publish(
            qc::to_message(sac->export_actor(), static_cast<uint64_t>(p.get<int64_t>("version"))));
        node.logger().info("publishing ", path, " (", sac->dims().task, "/", sac->dims().robot,
                           ", obs ", sac->dims().obs_dim, ", act ", sac->dims().act_dim,
                           ") on /qavatar/policy");
        std::cout << "weights_node ready" << std::endl;
        while (!shutdown.requested()) shutdown.wait_for(200ms);
        return qm::kExitSuccess;
      });
}
