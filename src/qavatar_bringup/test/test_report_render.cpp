// `qavatar report`'s page as a browser draws it: headless Chromium renders the HTML of a small
// synthetic set of runs to a PNG; the plots must be drawn (the methods' line colours present,
// the page not blank) and the browser console must stay silent. Skipped when chromium is not
// installed, unless CI is set (CI installs it with scripts/install-deps).
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "report/analysis.hpp"
#include "report/writers.hpp"

namespace fs = std::filesystem;
namespace qr = qavatar_bringup::report;

namespace {

std::string find_chromium() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path p = fs::path(dir) / name;
      if (::access(p.c_str(), X_OK) == 0) return p.string();
    }
  }
  return "";
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A run directory as `qavatar train` / `qavatar transfer` write it, with a made-up curve.
void make_run(const fs::path& dir, const std::string& task, const std::string& method, int seed,
              int evaluations, double slope) {
  std::string config =
      "# test\n" + std::string(method.empty() ? "train" : "transfer") +
      ":\n  ros__parameters:\n    robot: \"ur5e\"\n    seed: " + std::to_string(seed) +
      "\n    task: \"" + task + "\"\n";
  if (!method.empty()) config += "    qavatar.method: \"" + method + "\"\n";
  write(dir / "config.yaml", config);
  std::ostringstream csv;
  csv << "time/total_timesteps,eval/mean_reward,train/alpha,train/eps_td,train/eps_cd\n";
  for (int i = 1; i <= evaluations; ++i) {
    const double x = i / static_cast<double>(evaluations);
    csv << i * 2000 << "," << slope * i + 10 * std::sin(i + seed) << ",";
    if (method == "qavatar") {
      csv << 1.0 - 0.5 * x << "," << 2.0 * std::exp(-4 * x) << "," << 0.003 + 0.02 * x;
    } else {
      csv << ",,";
    }
    csv << "\n";
  }
  write(dir / "progress.csv", csv.str());
}

struct Rgba {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // [height, width, 4] RGBA8
};

Rgba read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Rgba out;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  image.format = PNG_FORMAT_RGBA;
  out.pixels.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr)) {
    png_image_free(&image);
    return Rgba{};
  }
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  return out;
}

// Pixels within 3 levels of `hex` ("#1f77b4") in every channel.
int count_colour(const Rgba& img, const std::string& hex) {
  const int r = std::stoi(hex.substr(1, 2), nullptr, 16),
            g = std::stoi(hex.substr(3, 2), nullptr, 16),
            b = std::stoi(hex.substr(5, 2), nullptr, 16);
  int n = 0;
  for (size_t i = 0; i + 3 < img.pixels.size(); i += 4) {
    if (std::abs(img.pixels[i] - r) <= 3 && std::abs(img.pixels[i + 1] - g) <= 3 &&
        std::abs(img.pixels[i + 2] - b) <= 3) {
      ++n;
    }
  }
  return n;
}

struct Rendered {
  int exit_code = -1;
  std::vector<std::string> console;  // the browser console's messages
  std::string log;
};

// Chromium logs each console message as "...:CONSOLE(line)] "text", source: ..." (at INFO
// or ERROR level); everything else on stderr (GPU, D-Bus, sandbox notes) is not the page's.
Rendered render(const std::string& chromium, const fs::path& html, const fs::path& png,
                const fs::path& work) {
  const fs::path log = work / "chromium.log";
  const std::string cmd = "timeout 50 '" + chromium +
                          "' --headless --disable-gpu --no-sandbox --hide-scrollbars "
                          "--enable-logging=stderr --v=0 --user-data-dir='" +
                          (work / "profile").string() + "' --screenshot='" + png.string() +
                          "' --window-size=1200,3000 'file://" + html.string() + "' > '" +
                          log.string() + "' 2>&1";
  Rendered r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    r.log += line + "\n";
    if (line.find(":CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) {
      r.console.push_back(line);
    }
  }
  return r;
}

class ReportRender : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = find_chromium();
    if (chromium_.empty()) {
      if (std::getenv("CI") != nullptr) {
        FAIL() << "chromium not found on PATH while CI is set (scripts/install-deps installs it)";
      }
      GTEST_SKIP() << "chromium not found on PATH (Debian package 'chromium'; "
                      "scripts/install-deps installs it); set CI to make this a failure";
    }
    char tmpl[] = "/tmp/test_report_render.XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    work_ = tmpl;
  }
  void TearDown() override {
    if (!work_.empty()) fs::remove_all(work_);
  }
  std::string chromium_;
  fs::path work_;
};

TEST_F(ReportRender, PlotsAreDrawnWithoutConsoleErrors) {
  make_run(work_ / "runs/door_qavatar_s0", "door", "qavatar", 0, 30, 8.0);
  make_run(work_ / "runs/door_qavatar_s1", "door", "qavatar", 1, 20, 7.0);  // shorter
  make_run(work_ / "runs/door_sac_s0", "door", "", 0, 25, 4.0);
  make_run(work_ / "runs/door_sac_s1", "door", "", 1, 25, 3.0);
  make_run(work_ / "runs/wipe_sac_s0", "wipe", "", 0, 25, 2.0);
  make_run(work_ / "runs/wipe_sac_s1", "wipe", "", 1, 25, 2.5);
  write(
      work_ / "baselines.jsonl",
      "{\"policy\":\"baseline:motionless\",\"task\":\"door\",\"robot\":\"ur5e\",\"mean_return\":5."
      "8}\n"
      "{\"policy\":\"baseline:random\",\"task\":\"door\",\"robot\":\"ur5e\",\"mean_return\":6.7}\n"
      "{\"policy\":\"baseline:motionless\",\"task\":\"wipe\",\"robot\":\"ur5e\",\"mean_return\":18."
      "2}\n");
  std::vector<qr::RunData> runs;
  for (const char* name : {"door_qavatar_s0", "door_qavatar_s1", "door_sac_s0", "door_sac_s1",
                           "wipe_sac_s0", "wipe_sac_s1"}) {
    runs.push_back(qr::load_run((work_ / "runs" / name).string()));
  }
  qr::AnalysisOptions options;
  options.resamples = 2000;
  const auto analysis =
      qr::analyse(runs, qr::load_baselines((work_ / "baselines.jsonl").string()), options);
  ASSERT_EQ(analysis.groups.size(), 3u);
  const std::string html = qr::render_html(analysis, {"qavatar report (test)", "baselines.jsonl"});

  // Self-contained: no script, no stylesheet link, no fetched resource of any kind.
  for (const char* banned : {"<script", "<link", "<img", "src=", "href=", "url(", "@import"}) {
    EXPECT_EQ(html.find(banned), std::string::npos) << "the page contains " << banned;
  }
  EXPECT_GE(std::count(html.begin(), html.end(), '\n'), 10);
  const fs::path page = work_ / "report.html", png = work_ / "report.png";
  write(page, html);

  const Rendered r = render(chromium_, page, png, work_);
  ASSERT_EQ(r.exit_code, 0) << "chromium failed:\n" << r.log;
  EXPECT_TRUE(r.console.empty()) << "console messages:\n" << r.log;
  const Rgba img = read_png(png.string());
  ASSERT_EQ(img.width, 1200) << "cannot decode " << png;
  ASSERT_EQ(img.height, 3000);

  // Not blank: many non-white pixels and many distinct colours (text, grids, lines, bands).
  size_t non_white = 0;
  std::set<uint32_t> colours;
  for (size_t i = 0; i + 3 < img.pixels.size(); i += 4) {
    const auto* p = &img.pixels[i];
    if (p[0] < 250 || p[1] < 250 || p[2] < 250) ++non_white;
    colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
  }
  EXPECT_GT(non_white, img.pixels.size() / 4 / 50) << "under 2 % of the page is drawn";
  EXPECT_GT(colours.size(), 100u);
  // The plots are drawn: each group's colour covers far more pixels than on the same page with
  // its curves (the <polyline>s) taken out, where only legends and bands remain.
  std::string no_curves = html;
  for (size_t at; (at = no_curves.find("<polyline")) != std::string::npos;) {
    no_curves.erase(at, no_curves.find("/>", at) + 2 - at);
  }
  const fs::path bare_page = work_ / "no_curves.html", bare_png = work_ / "no_curves.png";
  write(bare_page, no_curves);
  ASSERT_EQ(render(chromium_, bare_page, bare_png, work_).exit_code, 0);
  const Rgba bare = read_png(bare_png.string());
  for (const auto& g : analysis.groups) {
    const int drawn = count_colour(img, g.color), without = count_colour(bare, g.color);
    EXPECT_GT(drawn - without, 1000) << g.method << " (" << g.color << "): " << drawn << " pixels, "
                                     << without << " without the curves";
  }
}

// The console check itself: a page whose script throws must be caught by it, so a silent
// console above means a silent page and not a filter that matches nothing.
TEST_F(ReportRender, AThrowingPageIsDetected) {
  const fs::path page = work_ / "throws.html", png = work_ / "throws.png";
  write(page,
        "<!DOCTYPE html><html><body><p>x</p><script>throw new Error('report-test');</script>"
        "</body></html>\n");
  const Rendered r = render(chromium_, page, png, work_);
  ASSERT_EQ(r.exit_code, 0) << r.log;
  ASSERT_FALSE(r.console.empty()) << "the console filter missed a thrown error:\n" << r.log;
  EXPECT_NE(r.console.front().find("report-test"), std::string::npos) << r.console.front();
}

}  // namespace
