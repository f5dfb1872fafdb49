// The installed tools: `qavatar envs [--json]`, `qavatar render` (under xvfb-run when present)
// and their usage errors (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "qavatar_msgs/testing/child_process.hpp"

using qavatar_msgs::testing::Child;
using namespace std::chrono_literals;

namespace {

std::string all_output(Child& c) {
  std::string out;
  for (std::string line = c.read_line(); !line.empty(); line = c.read_line()) out += line + "\n";
  return out;
}

}  // namespace

TEST(Tools, EnvsListsEveryPairWithSizes) {
  Child c(QAVATAR_SIM_ENVS, {"--json"}, qavatar_msgs::testing::private_domain(3));
  const std::string out = all_output(c);
  EXPECT_EQ(c.wait(30s), 0);
  for (const char* row : {"{\"task\":\"door\",\"robot\":\"panda\",\"obs_dim\":46,\"act_dim\":8",
                          "{\"task\":\"door\",\"robot\":\"ur5e\",\"obs_dim\":51,\"act_dim\":7",
                          "{\"task\":\"wipe\",\"robot\":\"panda\",\"obs_dim\":37,\"act_dim\":7",
                          "{\"task\":\"wipe\",\"robot\":\"ur5e\",\"obs_dim\":34,\"act_dim\":6"}) {
    EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  }
  Child bad(QAVATAR_SIM_ENVS, {"--yaml"}, qavatar_msgs::testing::private_domain(3));
  EXPECT_EQ(bad.wait(30s), 2);
}

TEST(Tools, RenderUsageErrorsExitTwo) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--task", "dance", "--robot", "ur5e", "--out", "/tmp/x"},
           {"--task", "door", "--robot", "kuka", "--out", "/tmp/x"},
           {"--task", "door", "--robot", "ur5e"},
           {"--task", "door", "--robot", "ur5e", "--out", "/tmp/x", "--steps", "-1"}}) {
    Child c(QAVATAR_SIM_RENDER, args, qavatar_msgs::testing::private_domain(3));
    EXPECT_EQ(c.wait(30s), 2) << args[1] << " " << args[3];
  }
}

TEST(Tools, RenderWritesPngFiles) {
  if (!std::filesystem::exists("/usr/bin/xvfb-run")) GTEST_SKIP() << "xvfb-run not installed";
  const auto dir = std::filesystem::temp_directory_path() / ("qavatar_render_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  Child c("/usr/bin/xvfb-run", {"-a", QAVATAR_SIM_RENDER, "--task", "wipe", "--robot", "ur5e", "--out", dir.string(),
                                "--steps", "2", "--width", "160", "--height", "120"},
          qavatar_msgs::testing::private_domain(3));
  const std::string out = all_output(c);
  ASSERT_EQ(c.wait(60s), 0) << out;
  for (const char* name : {"wipe_ur5e.png", "wipe_ur5e_0001.png", "wipe_ur5e_0002.png"}) {
    std::ifstream in(dir / name, std::ios::binary);
    ASSERT_TRUE(in) << name;
    char sig[8];
    in.read(sig, 8);
    EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    EXPECT_GT(std::filesystem::file_size(dir / name), 1000u) << name;
  }
  std::filesystem::remove_all(dir);
}
