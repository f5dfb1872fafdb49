// `qavatar report --scaling`: the bench's JSON lines read back, the arms a learner serves, and
// the charts drawn from them (one polyline per method and series, the 0.95 reference).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "qavatar_msgs/errors.hpp"
#include "report/scaling.hpp"

namespace qr = qavatar_bringup::report;
namespace fs = std::filesystem;

namespace {

std::string line(const std::string& method, const std::string& mode, int sims, double collected,
                 double updates, double utd) {
  return "{\"bench\":\"scaling\",\"method\":\"" + method + "\",\"mode\":\"" + mode +
         "\",\"sims\":" + std::to_string(sims) +
         ",\"collected_per_s\":" + std::to_string(collected) +
         ",\"inserted_per_s\":" + std::to_string(collected) +
         ",\"updates_per_s\":" + std::to_string(updates) + ",\"utd\":" + std::to_string(utd) +
         ",\"cpu_learner\":0.9,\"cpu_sims\":0.2,\"cpu_policies\":0.1,\"cpu_server\":0.01,"
         "\"window_s\":50,\"blas\":\"openblas\",\"openblas_coretype\":\"Haswell\"}";
}

std::string write(const std::string& name, const std::vector<std::string>& lines) {
  const fs::path dir = fs::temp_directory_path() / ("qavatar_scaling_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream out(path);
  for (const auto& l : lines) out << l << "\n";
  return path.string();
}

std::vector<std::string> measured() {
  return {line("sac", "lockstep", 1, 115, 115, 1.0),
          line("sac", "lockstep", 2, 90, 90, 1.0),
          line("sac", "realtime", 1, 20, 20, 1.0),
          line("sac", "realtime", 2, 40, 40, 1.0),
          line("sac", "realtime", 4, 80, 60, 0.75),
          "",
          line("qavatar_cpu", "realtime", 1, 20, 19.5, 0.975),
          line("qavatar_cpu", "realtime", 2, 40, 30, 0.75)};
}

TEST(ReportScaling, TheBenchLinesAreReadBack) {
  const auto rows = qr::load_scaling(write("ok.jsonl", measured()));
  ASSERT_EQ(rows.size(), 7u);  // the blank line skipped
  EXPECT_EQ(rows[4].method, "sac");
  EXPECT_EQ(rows[4].mode, "realtime");
  EXPECT_EQ(rows[4].sims, 4);
  EXPECT_DOUBLE_EQ(rows[4].updates_per_s, 60.0);
  EXPECT_DOUBLE_EQ(rows[4].utd, 0.75);
  EXPECT_DOUBLE_EQ(rows[4].cpu_server, 0.01);
  EXPECT_EQ(rows[0].openblas_coretype, "Haswell");
}

TEST(ReportScaling, AMalformedLineIsAConfigErrorNamingItsLine) {
  const std::string path = write("bad.jsonl", {line("sac", "lockstep", 1, 1, 1, 1), "{\"x\":1}"});
  try {
    qr::load_scaling(path);
    FAIL() << "accepted a line without the bench's fields";
  } catch (const qavatar_msgs::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(qr::load_scaling(write("mode.jsonl", {line("sac", "fast", 1, 1, 1, 1)})),
               qavatar_msgs::ConfigError);
  EXPECT_THROW(qr::load_scaling(write("empty.jsonl", {""})), qavatar_msgs::ConfigError);
  for (const char* sims : {"0", "1e30", "2.5", "-3"}) {
    std::string bad = line("sac", "lockstep", 1, 1, 1, 1);
    bad.replace(bad.find("\"sims\":1"), 8, std::string("\"sims\":") + sims);
    EXPECT_THROW(qr::load_scaling(write("sims.jsonl", {bad})), qavatar_msgs::ConfigError) << sims;
  }
  EXPECT_THROW(qr::load_scaling("/nonexistent/scaling.jsonl"), qavatar_msgs::ConfigError);
}

TEST(ReportScaling, ArmsServedIsTheMostRealtimeSimsHoldingTheRatio) {
  const auto served = qr::arms_served(qr::load_scaling(write("served.jsonl", measured())), 0.95);
  ASSERT_EQ(served.size(), 2u);
  EXPECT_EQ(served[0].method, "sac");
  EXPECT_EQ(served[0].sims, 2);  // 4 sims held 0.75
  EXPECT_EQ(served[1].method, "qavatar_cpu");
  EXPECT_EQ(served[1].sims, 1);
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ReportScaling, TheChartsDrawEveryMethodAndTheReference) {
  const auto rows = qr::load_scaling(write("charts.jsonl", measured()));
  const std::string figures = qr::scaling_svg(rows);
  // lockstep: collected and updates per method (2 methods); realtime: UTD per method
  EXPECT_EQ(count(figures, "<polyline"), 6u);
  EXPECT_NE(figures.find("UTD 0.95"), std::string::npos);
  const std::string file = qr::scaling_svg_file(rows);
  EXPECT_EQ(file.rfind("<svg xmlns", 0), 0u);
  EXPECT_EQ(count(file, "<svg"), 3u);
  EXPECT_EQ(count(file, "</svg>"), 3u);
  const std::string page = qr::scaling_html(rows, "qavatar report --scaling x --out y");
  EXPECT_NE(page.find("sac 2; qavatar_cpu 1"), std::string::npos);
  EXPECT_EQ(count(page, "<tr><td"), 7u);
}

}  // namespace
