// The viewer under Xvfb: a screenshot of each shipped configuration is not blank, the run's
// steps.csv equals a headless run's, closing the window mid-run leaves a run directory marked
// incomplete, and without a display the error says what to do.
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string err;
};

class Viewer : public alm::test::TempDirTest {
 protected:
  Result sh(const std::string& cmd) const {
    const std::string err = file("err.txt");
    const int status = std::system((cmd + " >/dev/null 2>" + err).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, fs::exists(err) ? alm::io::read_file(err) : ""};
  }
  /// `alm ARGS` under xvfb-run: alm's own exit code (xvfb-run sometimes fails to clean up its
  /// temporary directory after the command has finished, and then exits 5 instead).
  Result xvfb(const std::string& args) const {
    const std::string code = file("code.txt");
    fs::remove(code);
    Result r = sh("xvfb-run -a -s '-screen 0 1600x1000x24' sh -c '" + std::string(ALM_BINARY) + args + "; echo $? > " + code + "'");
    if (fs::exists(code)) r.code = std::stoi(alm::io::read_file(code));
    return r;
  }
};

const std::string kAlm = ALM_BINARY;
const std::string kConfigs = std::string(ALM_SOURCE_DIR) + "/configs/";

TEST_F(Viewer, ScreenshotsShowTheRunAndTheRunIsTheHeadlessOne) {
  for (const char* config : {"particle", "particle-random", "arm2", "arm2-random"}) {
    const std::string c = std::string(config);
    const std::string extra = c == "arm2-random" ? " --set arm.flail_budget=3000" : "";
    auto r = xvfb(" view " + kConfigs + c + ".toml --screenshot " + file(c + ".png") + " --after 2 --out " + file(c + "-view") + extra);
    ASSERT_EQ(r.code, 0) << c << ": " << r.err;
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load(file(c + ".png").c_str(), &w, &h, &n, 3);
    ASSERT_NE(img, nullptr) << c;
    EXPECT_EQ(w, 1400);
    EXPECT_EQ(h, 900);
    std::set<int> colours;
    long bright = 0;
    for (int i = 0; i < w * h; ++i) {
      const int rgb = img[3 * i] << 16 | img[3 * i + 1] << 8 | img[3 * i + 2];
      colours.insert(rgb);
      bright += img[3 * i] > 200 && img[3 * i + 1] > 200 && img[3 * i + 2] > 200;
    }
    stbi_image_free(img);
    EXPECT_GT(colours.size(), 50u) << c << ": the screenshot looks blank";
    EXPECT_GT(bright, w * h / 10) << c << ": the plots' white areas are missing";
    r = sh(kAlm + " run " + kConfigs + c + ".toml --out " + file(c + "-headless") + extra);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(alm::io::read_file(file(c + "-view/steps.csv")), alm::io::read_file(file(c + "-headless/steps.csv"))) << c;
    EXPECT_TRUE(fs::exists(file(c + "-view/summary.json")));
  }
}

// A family's held-out movements are drawn in the explored space and each one's nMSE in the run
// panel, coloured by the thresholds (early in a run: above them, red); the run stays the headless one.
TEST_F(Viewer, AFamilysHeldOutMovementsAreShownWithTheirNmse) {
  auto red_pixels = [](const std::string& png) {
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load(png.c_str(), &w, &h, &n, 3);
    long red = 0;
    for (int i = 0; img && i < w * h; ++i) {
      const int r = img[3 * i], g = img[3 * i + 1], b = img[3 * i + 2];
      red += r > 150 && g < 110 && b < 110 && std::abs(g - b) < 25;  // the held-out colour above the thresholds, not the orange of exploring
    }
    stbi_image_free(img);
    return red;
  };
  const std::string family = " --set family.waypoint_range=0.3 --set family.heldout=6 --set curriculum=cover --set max_trials=2";
  auto r = xvfb(" view " + kConfigs + "arm2.toml --screenshot " + file("family.png") + " --after 5 --out " + file("family-view") + family);
  ASSERT_EQ(r.code, 0) << r.err;
  r = xvfb(" view " + kConfigs + "arm2.toml --screenshot " + file("plain.png") + " --after 5 --out " + file("plain-view") + " --set max_trials=2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(red_pixels(file("family.png")), 2000);
  EXPECT_LT(red_pixels(file("plain.png")), 200);
  r = sh(kAlm + " run " + kConfigs + "arm2.toml --out " + file("family-headless") + family);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(alm::io::read_file(file("family-view/steps.csv")), alm::io::read_file(file("family-headless/steps.csv")));
  // an adaptive curriculum's candidates, the one chosen in magenta (its path and its score's bar)
  auto magenta_pixels = [](const std::string& png) {
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load(png.c_str(), &w, &h, &n, 3);
    long m = 0;
    for (int i = 0; img && i < w * h; ++i) m += img[3 * i] > 200 && img[3 * i + 1] < 40 && img[3 * i + 2] > 160;
    stbi_image_free(img);
    return m;
  };
  const std::string adaptive = " --set family.waypoint_range=0.3 --set family.heldout=6 --set curriculum=max_uncertainty --set family.candidates=16 --set max_trials=3";
  r = xvfb(" view " + kConfigs + "arm2.toml --screenshot " + file("choice.png") + " --after 5 --out " + file("choice-view") + adaptive);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(magenta_pixels(file("choice.png")), 400);
  EXPECT_LT(magenta_pixels(file("family.png")), 20);  // cover chooses nothing
  EXPECT_TRUE(fs::exists(file("choice-view/family_choices.csv")));
  // a replay shows them again from family_choices.csv; a damaged row is named with its line
  r = xvfb(" view " + file("choice-view") + " --screenshot " + file("choice-replay.png") + " --after 5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(magenta_pixels(file("choice-replay.png")), 400);
  std::string csv = alm::io::read_file(file("choice-view/family_choices.csv"));
  csv.insert(csv.find('\n') + 1, "2,x,0,0.5\n");
  alm::io::write_atomically(file("choice-view/family_choices.csv"), csv);
  r = xvfb(" view " + file("choice-view") + " --screenshot " + file("never.png") + " --after 5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("family_choices.csv:2: not a row of family_choices.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("never.png")));
}

// The particle's family: its held-out plans in the explored space (x, xdot), red early in a run,
// and an adaptive curriculum's candidates with the one chosen in magenta; a replay scrubbed back
// to a trial shows the choice made for that trial, not the last one.
TEST_F(Viewer, AParticleFamilysPlansAndEachTrialsChoiceAreShown) {
  // (red, magenta) pixels in the top-right panel of a screenshot, and its magenta mask
  struct Pixels {
    long red = 0, magenta = 0;
    std::vector<bool> mask;
  };
  auto pixels = [&](const std::string& png) {
    Pixels out;
    int w = 0, h = 0, n = 0;
    unsigned char* img = stbi_load(file(png).c_str(), &w, &h, &n, 3);
    for (int y = 30; img && y < h / 2; ++y)
      for (int x = w / 2; x < w; ++x) {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * w + x);
        const int r = img[i], g = img[i + 1], b = img[i + 2];
        out.red += r > 150 && g < 110 && b < 110 && std::abs(g - b) < 25;
        const bool m = r > 200 && g < 40 && b > 160;
        out.magenta += m;
        out.mask.push_back(m);
      }
    stbi_image_free(img);
    return out;
  };
  // of the magenta pixels of a, the share that are magenta in b
  auto shared_magenta = [](const Pixels& a, const Pixels& b) {
    long both = 0;
    for (std::size_t i = 0; i < a.mask.size() && i < b.mask.size(); ++i) both += a.mask[i] && b.mask[i];
    return a.magenta > 0 ? static_cast<double>(both) / static_cast<double>(a.magenta) : 0.0;
  };
  const std::string family =
      " --set family.start_range=2 --set family.goal_range=2 --set curriculum=max_uncertainty --set family.candidates=16 --set max_trials=3";
  auto r = xvfb(" view " + kConfigs + "particle.toml --screenshot " + file("live.png") + " --after 30 --out " + file("fam") + family);
  ASSERT_EQ(r.code, 0) << r.err;
  const Pixels live = pixels("live.png");
  EXPECT_GT(live.red, 500) << "the held-out plans are missing";
  EXPECT_GT(live.magenta, 200) << "the candidate chosen is missing";
  r = sh(kAlm + " run " + kConfigs + "particle.toml --out " + file("fam-headless") + family);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(alm::io::read_file(file("fam/steps.csv")), alm::io::read_file(file("fam-headless/steps.csv")));
  // the samples the live window showed: up to the first at or after t = 30 s of its trial
  long shown = 0;
  int trial = 0;
  {
    std::istringstream rows(alm::io::read_file(file("fam/steps.csv")));
    std::string row;
    std::getline(rows, row);
    while (std::getline(rows, row)) {
      ++shown;
      const auto a = row.find(',') + 1, b = row.find(',', a) + 1;
      trial = std::stoi(row.substr(a, b - a - 1));
      if (std::stod(row.substr(b)) >= 30.0) break;
    }
  }
  ASSERT_GE(trial, 2) << "the screenshot is in the first trial: the test no longer scrubs back to an earlier choice";
  r = xvfb(" view " + file("fam") + " --screenshot " + file("scrubbed.png") + " --scrub " + std::to_string(shown));
  ASSERT_EQ(r.code, 0) << r.err;
  r = xvfb(" view " + file("fam") + " --screenshot " + file("whole.png") + " --scrub 1000000");
  ASSERT_EQ(r.code, 0) << r.err;
  const Pixels scrubbed = pixels("scrubbed.png"), whole = pixels("whole.png");
  EXPECT_GT(shared_magenta(live, scrubbed), 0.9) << "scrubbed back to trial " << trial << ", the replay shows another trial's choice";
  EXPECT_LT(shared_magenta(live, whole), 0.5) << "the last trial's choice looks like trial " << trial << "'s";
}

// alm view RUN_DIR shows a finished run again from its records: the same
// explored space at the same time as the live window drew it, and nothing written into the run.
TEST_F(Viewer, ARunDirectoryIsReplayedFromItsRecords) {
  auto r = xvfb(" view " + kConfigs + "particle.toml --screenshot " + file("live.png") + " --after 3 --out " + file("p"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::set<std::string> before;
  for (const auto& e : fs::directory_iterator(file("p"))) before.insert(e.path().filename().string());
  const std::string steps = alm::io::read_file(file("p/steps.csv"));
  r = xvfb(" view " + file("p") + " --screenshot " + file("replay.png") + " --after 3");
  ASSERT_EQ(r.code, 0) << r.err;
  std::set<std::string> after;
  for (const auto& e : fs::directory_iterator(file("p"))) after.insert(e.path().filename().string());
  EXPECT_EQ(before, after);
  EXPECT_EQ(alm::io::read_file(file("p/steps.csv")), steps);
  // the fraction of the top-right panel (the explored space, drawn from the records alone) in
  // which two screenshots agree
  auto agreement = [&](const std::string& a, const std::string& b) {
    int w = 0, h = 0, n = 0, w2 = 0, h2 = 0;
    unsigned char* x1 = stbi_load(file(a).c_str(), &w, &h, &n, 3);
    unsigned char* x2 = stbi_load(file(b).c_str(), &w2, &h2, &n, 3);
    double f = -1;
    if (x1 && x2 && w == w2 && h == h2) {
      long same = 0, total = 0;
      for (int y = 30; y < h / 2; ++y)
        for (int x = w / 2; x < w; ++x, ++total) {
          const std::size_t i = 3 * (static_cast<std::size_t>(y) * w + x);
          same += x1[i] == x2[i] && x1[i + 1] == x2[i + 1] && x1[i + 2] == x2[i + 2];
        }
      f = static_cast<double>(same) / static_cast<double>(total);
    }
    stbi_image_free(x1);
    stbi_image_free(x2);
    return f;
  };
  EXPECT_GT(agreement("live.png", "replay.png"), 0.99);
  // the scrub slider's state: every record read, the first N shown (N: the live window's samples
  // at t = 3 s, up to the first at or after it) draws what the live window drew at t = 3 s
  long shown = 0;
  {
    std::istringstream rows(steps);
    std::string row;
    std::getline(rows, row);
    while (std::getline(rows, row)) {
      ++shown;
      const auto a = row.find(',') + 1;
      if (std::stod(row.substr(row.find(',', a) + 1)) >= 3.0) break;
    }
  }
  r = xvfb(" view " + file("p") + " --screenshot " + file("scrubbed.png") + " --scrub " + std::to_string(shown));
  ASSERT_EQ(r.code, 0) << r.err;
  r = xvfb(" view " + file("p") + " --screenshot " + file("whole.png") + " --scrub 1000000");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(agreement("live.png", "scrubbed.png"), 0.99);
  EXPECT_LT(agreement("live.png", "whole.png"), agreement("live.png", "scrubbed.png")) << "the whole run looks like its first 3 s";
  EXPECT_NE(sh(kAlm + " view " + kConfigs + "particle.toml --scrub 10").err.find("only a replay"), std::string::npos);
  // a damaged record is an error naming the file and line
  fs::create_directories(file("bad"));
  fs::copy_file(file("p/config.toml"), file("bad/config.toml"));
  fs::copy_file(file("p/model.alm"), file("bad/model.alm"));
  alm::io::write_atomically(file("bad/steps.csv"), steps.substr(0, steps.find('\n', steps.find('\n') + 1)) + "\n1,1,0.02,oops\n");
  r = xvfb(" view " + file("bad") + " --screenshot " + file("bad.png") + " --after 5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("steps.csv:3"), std::string::npos) << r.err;
  // a run of an older ALM, whose steps.csv lacks a column: the replay says which
  const std::string header = steps.substr(0, steps.find('\n'));
  const auto col = header.find(",tau_true0");
  ASSERT_NE(col, std::string::npos);
  alm::io::write_atomically(file("bad/steps.csv"), header.substr(0, col) + header.substr(col + 10) + "\n");
  r = xvfb(" view " + file("bad") + " --screenshot " + file("older.png") + " --after 5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("steps.csv:1: not the columns of a steps.csv this ALM writes for 1 joint(s): it lacks tau_true0"), std::string::npos) << r.err;
}

TEST_F(Viewer, ResizingThenClosingTheWindowMidRunLeavesAnIncompleteRunDirectory) {
  const auto r = xvfb(" view " + kConfigs + "arm2-random.toml --speed 1 --close-after 1.5 --out " + file("closed"));
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_TRUE(fs::exists(file("closed/INCOMPLETE")));
  EXPECT_TRUE(fs::exists(file("closed/steps.csv")));
  EXPECT_FALSE(fs::exists(file("closed/summary.json")));
}

TEST_F(Viewer, NoDisplayGivesAClearError) {
  const auto r = sh("env -u DISPLAY -u WAYLAND_DISPLAY " + kAlm + " view " + kConfigs + "particle.toml --out " + file("nodisplay"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("error: no display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("alm run"), std::string::npos) << r.err;
}

}  // namespace
