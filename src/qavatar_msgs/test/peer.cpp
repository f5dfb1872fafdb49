// Test peer for the multi-process tests: a separate process that publishes over the runtime.
//   mode=transitions: waits for a subscriber, publishes `count` reliable Transitions (step 0..N-1),
//                     waits until all are acknowledged, prints "done", exits 0.
//   mode=latched:     publishes PolicyWeights versions 1..count on a latched topic, prints
//                     "ready", then runs until SIGINT/SIGTERM and exits 0.
#include <iostream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/node_main.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qm = qavatar_msgs;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  return qm::node_main(
      "msgs_test_peer", argc, argv,
      [](qm::Parameters& params) {
        params.declare_choice("mode", "transitions", {"transitions", "latched"}, "what to publish");
        params.declare_range("count", int64_t{10000}, 1, 1e7, "messages to publish");
        params.declare("qos_profiles_file", std::string(), "Fast DDS XML profiles file");
        params.declare("qos", std::string("reliable_keep_all"),
                       "QoS of the transitions topic: a preset or profile:<name>");
      },
      [&](qm::ShutdownSignal& shutdown, const qm::Parameters& params) {
        qm::NodeOptions options{-1, params.get<std::string>("qos_profiles_file")};
        options.dds_call_timeout_s = 0;  // it waits up to 60 s for acknowledgements, on purpose
        qm::Node node("msgs_test_peer", options);
        const auto count = static_cast<uint32_t>(params.get<int64_t>("count"));
        if (params.get<std::string>("mode") == "transitions") {
          auto pub = node.create_publisher<qm::msg::Transition>(
              "/test/transition", qm::Qos::from_name(params.get<std::string>("qos")));
          if (!pub->wait_for_matched(1, 30s)) throw std::runtime_error("no subscriber matched");
          qm::msg::Transition t;
          t.obs(std::vector<float>(51, 0.1f));
          t.action(std::vector<float>(7, 0.2f));
          t.next_obs(std::vector<float>(51, 0.3f));
          for (uint32_t i = 0; i < count && !shutdown.requested(); ++i) {
            t.step(i);
            t.reward(static_cast<float>(i));
            while (!pub->publish(t) && !shutdown.requested()) {
            }
          }
          if (!pub->wait_for_acknowledgments(60s)) throw std::runtime_error("not acknowledged");
          std::cout << "done" << std::endl;
          return 0;
        }
        auto pub =
            node.create_publisher<qm::msg::PolicyWeights>("/test/policy", qm::Qos::latched());
        for (uint32_t v = 1; v <= count; ++v) {
          qm::msg::PolicyWeights w;
          w.version(v);
          w.values(std::vector<float>(1000, static_cast<float>(v)));
          pub->publish(w);
        }
        std::cout << "ready" << std::endl;
        shutdown.wait();
        node.logger().info("stopping on signal ", shutdown.signal_number());
        return 0;
      });
}
