// The installed tools: `qavatar envs [--json]`, `qavatar render` (under xvfb-run when present)
// and their usage errors (exit 2); the PNG writer decoded back with libpng.
#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../tools/png_writer.hpp"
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
  const auto dir =
      std::filesystem::temp_directory_path() / ("qavatar_render_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  Child c("/usr/bin/xvfb-run",
          {"-a", QAVATAR_SIM_RENDER, "--task", "wipe", "--robot", "ur5e", "--out", dir.string(),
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

TEST(PngWriter, DecodesBackToExactlyThePixelsWritten) {
  const int width = 37, height = 23;  // odd sizes: rows are not multiples of anything
  std::vector<uint8_t> rgb(3 * width * height);
  std::mt19937 rng(7);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = i < rgb.size() / 2 ? rng() & 0xFF : i % 3 * 100;
  const auto path =
      std::filesystem::temp_directory_path() / ("qavatar_png_" + std::to_string(getpid()) + ".png");
  qavatar_sim::write_png(path.string(), width, height, rgb);

  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << image.message;
  EXPECT_EQ(image.width, static_cast<png_uint_32>(width));
  EXPECT_EQ(image.height, static_cast<png_uint_32>(height));
  EXPECT_EQ(image.format,
            static_cast<png_uint_32>(PNG_FORMAT_RGB));  // the file itself: 8-bit RGB, no alpha
  image.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> decoded(PNG_IMAGE_SIZE(image));
  ASSERT_TRUE(png_image_finish_read(&image, nullptr, decoded.data(), 0, nullptr)) << image.message;
  EXPECT_EQ(decoded, rgb);
  std::filesystem::remove(path);
}

TEST(PngWriter, RejectsAWrongBufferAndNamesAnUnwritablePath) {
  EXPECT_THROW(qavatar_sim::write_png("/tmp/never.png", 4, 4, std::vector<uint8_t>(47)),
               std::invalid_argument);
  try {
    qavatar_sim::write_png("/nonexistent_dir/x.png", 2, 2, std::vector<uint8_t>(12));
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.png"), std::string::npos) << e.what();
  }
}
