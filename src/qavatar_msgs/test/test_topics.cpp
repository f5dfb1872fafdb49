// The wire contract's table: every entry usable by a node, and docs/node_graph.md printing the
// same table (so a change to one without the other fails here).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/topics.hpp"

namespace t = qavatar_msgs::topics;

namespace {

// The table's "a -> b" as the docs print it, "a → b".
std::string arrow(std::string flow) {
  const size_t at = flow.find("->");
  if (at != std::string::npos) flow.replace(at, 2, "\u2192");
  return flow;
}

}  // namespace

TEST(Topics, EveryTopicHasAUniqueValidNameAndAKnownQosPreset) {
  std::set<std::string> names;
  for (const t::Spec& s : t::table()) {
    const std::string name = t::name(s.topic, "ur5e");
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    EXPECT_NO_THROW(qavatar_msgs::dds_topic_name(name)) << name;
    EXPECT_NO_THROW(t::qos(s.topic)) << name << ": preset " << s.qos;
    EXPECT_EQ(s.per_arm, name.rfind("/ur5e/", 0) == 0) << name;
  }
  EXPECT_EQ(t::name(t::Topic::kObservation, "arm_1"), "/arm_1/observation");
  EXPECT_EQ(t::name(t::Topic::kLearnerFeedback, "ignored"), "/qavatar/learner_feedback");
  EXPECT_EQ(t::ros2_velocity_commands(""), "/forward_velocity_controller/commands");
  EXPECT_EQ(t::ros2_joint_states("left"), "/left/joint_states");
}

TEST(Topics, TheDocsTableIsTheCodesTable) {
  std::ifstream in(QAVATAR_DOCS_DIR "/node_graph.md");
  ASSERT_TRUE(in) << "cannot read " << QAVATAR_DOCS_DIR "/node_graph.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const size_t section = doc.find("## The wire contract");
  ASSERT_NE(section, std::string::npos) << "docs/node_graph.md lacks '## The wire contract'";
  const size_t end = doc.find("\n## ", section + 1);
  const std::string part = doc.substr(section, end - section);
  size_t rows = 0;
  std::istringstream lines(part);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("| `/", 0) == 0) ++rows;
  EXPECT_EQ(rows, t::table().size()) << "the docs table has another number of topics";
  for (const t::Spec& s : t::table()) {
    const std::string name = s.per_arm ? std::string("/<ns>/") + s.name : std::string(s.name);
    const std::string row =
        "| `" + name + "` | `" + s.type + "` | " + arrow(s.flow) + " | `" + s.qos + "` |";
    EXPECT_NE(part.find(row), std::string::npos) << "docs/node_graph.md lacks the row\n" << row;
  }
}
