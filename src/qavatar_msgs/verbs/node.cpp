// `qavatar node list`: the participants of the domain by node name, with the namespace their
// topics give them.
#include <iostream>

#include "cli.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/introspection/graph.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qm = qavatar_msgs;

namespace {

const char* kUsage =
    "usage: qavatar node list [-a] [--wait S]\n"
    "\n"
    "The nodes (DDS participants) of the domain given by ROS_DOMAIN_ID (default 0), sorted,\n"
    "one per line as /<namespace>/<name>. The name is the participant's (a qavatar node's\n"
    "name); the namespace is the common namespace of the topics it publishes (else of those it\n"
    "subscribes), '/' when they share none.\n"
    "  -a, --all   also the hidden nodes (names starting with '_', such as this command's own)\n"
    "  --wait S    discovery period before listing (default 2 s)\n"
    "Exit codes: 0 success, 1 runtime failure, 2 usage error.\n";

int list(qm::verbs::ArgCursor& args) {
  bool all = false;
  double wait_s = 2.0;
  std::string value;
  while (!args.done()) {
    if (args.flag("-a") || args.flag("--all")) {
      all = true;
    } else if (args.option("--wait", nullptr, &value)) {
      wait_s = qm::verbs::parse_seconds("--wait", value);
    } else {
      throw qm::verbs::unknown_argument("qavatar node list", args.peek());
    }
  }
  qm::ShutdownSignal shutdown;
  qm::Node node(qm::verbs::kCliNodeName, qm::verbs::cli_node_options());
  if (shutdown.wait_for(std::chrono::duration<double>(wait_s))) return qm::kExitSuccess;
  for (const auto& name : qm::introspection::node_names(node.graph(), all)) {
    std::cout << name << "\n";
  }
  return qm::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar node", [&] {
    const std::string sub = argc > 1 ? argv[1] : "";
    if (qm::verbs::asks_for_help(argc, argv)) {
      std::cout << kUsage;
      return qm::kExitSuccess;
    }
    qm::verbs::ArgCursor args(argc, argv, 2);
    if (sub == "list") return list(args);
    if (sub.empty()) throw qm::ConfigError("missing subcommand (list; see --help)");
    throw qm::ConfigError("unknown subcommand '" + sub + "' (known: list)");
  });
}
