// ROS 2 style parameters: files, wildcard sections, -p overrides, and every error case.
#include <fstream>

#include <gtest/gtest.h>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qm = qavatar_msgs;

namespace {

const std::string kData = QAVATAR_TEST_DATA;

qm::Parameters declared() {
  qm::Parameters p("test_node");
  p.declare_range("env_id", int64_t{0}, 0, 1000, "environment index");
  p.declare_range("rate_hz", 20.0, 0.1, 1000.0, "control rate");
  p.declare_choice("mode", "realtime", {"lockstep", "realtime"}, "stepping mode");
  p.declare("gains", std::vector<double>{}, "joint gains");
  p.declare("names", std::vector<std::string>{}, "joint names");
  p.declare("sac.lr", 1e-3, "learning rate");
  p.declare("sac.enabled", false, "use SAC");
  return p;
}

// Runs parse_command_line on a vector of strings.
bool parse(qm::Parameters& p, std::vector<std::string> args) {
  args.insert(args.begin(), "test_node");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return p.parse_command_line(static_cast<int>(argv.size()), argv.data());
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const qm::ConfigError& e) {
    return e.what();
  }
  return "<no ConfigError>";
}

TEST(Parameters, DefaultsWhenNothingGiven) {
  auto p = declared();
  EXPECT_FALSE(parse(p, {}));
  EXPECT_EQ(p.get<int64_t>("env_id"), 0);
  EXPECT_EQ(p.get<std::string>("mode"), "realtime");
  EXPECT_EQ(p.source("env_id"), "default");
}

TEST(Parameters, ValidFileWithWildcardAndNodeSection) {
  auto p = declared();
  parse(p, {"--params-file", kData + "/valid.yaml"});
  EXPECT_EQ(p.get<int64_t>("env_id"), 4);            // node section wins over /**
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 10.0);  // integer promoted to double
  EXPECT_EQ(p.get<std::string>("mode"), "lockstep");
  EXPECT_EQ(p.get<std::vector<double>>("gains"), (std::vector<double>{1, 2.5, 3}));
  EXPECT_EQ(p.get<std::vector<std::string>>("names"), (std::vector<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(p.get<double>("sac.lr"), 3e-4);  // nested map flattened with dots
  EXPECT_TRUE(p.get<bool>("sac.enabled"));
  EXPECT_EQ(p.source("env_id"), kData + "/valid.yaml");
}

TEST(Parameters, OverridesWinOverFilesWhateverTheirOrder) {
  auto p = declared();
  parse(p, {"-p", "env_id:=9", "--params-file", kData + "/valid.yaml", "-p", "mode:=realtime"});
  EXPECT_EQ(p.get<int64_t>("env_id"), 9);
  EXPECT_EQ(p.get<std::string>("mode"), "realtime");
  EXPECT_EQ(p.source("env_id"), "-p");
  EXPECT_DOUBLE_EQ(p.get<double>("rate_hz"), 10.0);  // untouched by -p: from the file
}

TEST(Parameters, LaterFilesWinOverEarlierOnes) {
  auto p = declared();
  parse(p, {"--params-file", kData + "/valid.yaml", "--params-file", kData + "/second.yaml"});
  EXPECT_EQ(p.get<int64_t>("env_id"), 7);
  EXPECT_EQ(p.get<std::string>("mode"), "lockstep");  // only in the first file
}

TEST(Parameters, OverrideValuesAreTypedAsYaml) {
  auto p = declared();
  parse(p, {"-p", "gains:=[0.5, 1]", "-p", "sac.enabled:=true", "-p", "sac.lr:=1e-4"});
  EXPECT_EQ(p.get<std::vector<double>>("gains"), (std::vector<double>{0.5, 1.0}));
  EXPECT_TRUE(p.get<bool>("sac.enabled"));
  EXPECT_DOUBLE_EQ(p.get<double>("sac.lr"), 1e-4);
}

TEST(Parameters, HelpIsReportedNotApplied) {
  auto p = declared();
  EXPECT_TRUE(parse(p, {"--help"}));
  EXPECT_NE(p.help().find("env_id (integer, default 0"), std::string::npos);
}

TEST(ParameterErrors, MissingFileNamesTheFile) {
  auto p = declared();
  const auto msg = error_of([&] { parse(p, {"--params-file", "/nonexistent/x.yaml"}); });
  EXPECT_NE(msg.find("/nonexistent/x.yaml"), std::string::npos) << msg;
}

TEST(ParameterErrors, UnknownKeyNamesKeyAndFile) {
  auto p = declared();
  const auto msg = error_of([&] { p.load_file(kData + "/unknown_key.yaml"); });
  EXPECT_NE(msg.find("unknown parameter 'env_idd'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown_key.yaml"), std::string::npos) << msg;
}

TEST(ParameterErrors, WrongTypeNamesKeyFileAndBothTypes) {
  auto p = declared();
  const auto msg = error_of([&] { p.load_file(kData + "/wrong_type.yaml"); });
  EXPECT_NE(msg.find("'env_id' expects integer, found string"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wrong_type.yaml"), std::string::npos) << msg;
}

TEST(ParameterErrors, MalformedYamlNamesTheFile) {
  auto p = declared();
  const auto msg = error_of([&] { p.load_file(kData + "/malformed.yaml"); });
  EXPECT_NE(msg.find("malformed.yaml: malformed YAML"), std::string::npos) << msg;
}

// Found by fuzz_parameters: a key that is a map ("? ..." syntax) escaped as a yaml-cpp
// conversion exception (exit 1, or std::terminate outside guarded_main) instead of exit 2.
TEST(ParameterErrors, KeyThatIsAMapIsAConfigErrorNamingTheFile) {
  auto p = declared();
  const auto msg = error_of([&] { p.load_file(kData + "/complex_key.yaml"); });
  EXPECT_NE(msg.find("complex_key.yaml: a key must be a plain name"), std::string::npos) << msg;
}

TEST(ParameterErrors, FileWithoutThisNodesSectionIsAnError) {
  auto p = declared();
  const auto msg = error_of([&] { p.load_file(kData + "/no_section.yaml"); });
  EXPECT_NE(msg.find("no section for node 'test_node'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tset_node"), std::string::npos) << msg;
}

TEST(ParameterErrors, OutOfRangeNamesTheRange) {
  auto p = declared();
  const auto msg = error_of([&] { p.load_file(kData + "/out_of_range.yaml"); });
  EXPECT_NE(msg.find("'rate_hz' = 5000.0 is out of range [0.1, 1000]"), std::string::npos) << msg;
}

TEST(ParameterErrors, BadChoiceListsTheChoices) {
  auto p = declared();
  const auto msg = error_of([&] { p.set_override("mode:=turbo"); });
  EXPECT_NE(msg.find("not one of: lockstep, realtime"), std::string::npos) << msg;
}

TEST(ParameterErrors, BadOverrideSyntax) {
  auto p = declared();
  EXPECT_NE(error_of([&] { p.set_override("env_id=3"); }).find("name:=value"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set_override("nope:=3"); }).find("unknown parameter 'nope'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { p.set_override("env_id:=1.5"); }).find("expects integer, found double"),
            std::string::npos);
}

TEST(ParameterErrors, UnknownArgumentAndMissingValue) {
  auto p = declared();
  EXPECT_NE(error_of([&] { parse(p, {"--verbose"}); }).find("unknown argument '--verbose'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse(p, {"--params-file"}); }).find("needs a value"),
            std::string::npos);
}

TEST(ParameterErrors, FailedAssignmentLeavesValueUnchanged) {
  auto p = declared();
  EXPECT_THROW(p.set_override("env_id:=5000"), qm::ConfigError);
  EXPECT_EQ(p.get<int64_t>("env_id"), 0);
}

TEST(Parameters, ResolvedYamlLoadsBackToTheSameValues) {
  auto p = declared();
  parse(p, {"--params-file", kData + "/valid.yaml"});
  const std::string path = ::testing::TempDir() + "/resolved.yaml";
  {
    std::ofstream out(path);
    out << p.to_yaml();
  }
  auto q = declared();
  q.load_file(path);
  EXPECT_EQ(q.get<int64_t>("env_id"), 4);
  EXPECT_DOUBLE_EQ(q.get<double>("rate_hz"), 10.0);
  EXPECT_EQ(q.get<std::vector<double>>("gains"), (std::vector<double>{1, 2.5, 3}));
  EXPECT_DOUBLE_EQ(q.get<double>("sac.lr"), 3e-4);
}

// Strings are free text (paths, names): one with a colon, quotes, a hash and a newline must
// come back unchanged, as must doubles to the last bit.
TEST(Parameters, ResolvedYamlEscapesStrings) {
  qm::Parameters p("test_node");
  p.declare("label", std::string(), "free text");
  p.declare("names", std::vector<std::string>{}, "names");
  p.declare("gain", 0.1, "a double");
  const std::string tricky = "a: \"quoted\" 'x' # not a comment\nsecond line";
  p.set("label", tricky, "test");
  p.set("names", std::vector<std::string>{"x: y", "#z"}, "test");
  p.set("gain", 1.0 / 3.0, "test");
  const std::string path = ::testing::TempDir() + "/escaped.yaml";
  {
    std::ofstream out(path);
    out << p.to_yaml();
  }
  qm::Parameters q("test_node");
  q.declare("label", std::string(), "free text");
  q.declare("names", std::vector<std::string>{}, "names");
  q.declare("gain", 0.1, "a double");
  q.load_file(path);
  EXPECT_EQ(q.get<std::string>("label"), tricky);
  EXPECT_EQ(q.get<std::vector<std::string>>("names"), (std::vector<std::string>{"x: y", "#z"}));
  EXPECT_EQ(q.get<double>("gain"), 1.0 / 3.0);
}

}  // namespace
