// `mapstation --screenshot` end to end: a PNG for a view with something in it, a PNG with a note
// for a view with nothing of its kind yet, a clear error and exit 1 for a bad session, exit 2 for
// bad usage.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>  // the PNGs' pixels

#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gui_test_session.hpp"
#include "run_mapstation.hpp"
#include "test_data.hpp"

namespace mapstation {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Width and height from the PNG's IHDR chunk.
std::pair<int, int> pngSize(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char header[24] = {0};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (!in || !std::equal(signature, signature + 8, header)) return {0, 0};
  auto be32 = [&](int at) { return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3]; };
  return {be32(16), be32(20)};
}

TEST(ScreenshotCli, WritesAPngForEachViewWithContent) {
  const auto dir = test::freshTempDir("screenshot_cli");
  test::makeGuiTestSession(dir / "session", 4, 2);
  for (const std::string view : {"map", "graph", "loops"}) {
    const auto png = dir / (view + ".png");
    const auto run = test::runMapstation({"--screenshot", png.string(), (dir / "session").string(), "--view", view, "--size", "320x200"});
    EXPECT_EQ(run.exit_code, 0) << view << ": " << run.err;
    EXPECT_TRUE(contains(run.out, "wrote")) << run.out;
    EXPECT_EQ(pngSize(png), std::make_pair(320, 200)) << view;
  }
}

// The note's pixels: light text on its dark box (darker than the views' backgrounds, 24 26 30 at
// the darkest) near the top of the picture, centred.
struct NoteBand {
  std::size_t text = 0, box = 0;
};
NoteBand noteBand(const std::filesystem::path& png) {
  NoteBand band;
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  if (image.empty()) return band;
  for (int y = 16; y < 48 && y < image.rows; ++y) {
    for (int x = image.cols / 4; x < 3 * image.cols / 4; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      band.text += p[0] >= 200 && p[1] >= 200 && p[2] >= 200;
      band.box += p[0] < 15 && p[1] < 15 && p[2] < 15;  // darker than any view's background
    }
  }
  return band;
}

TEST(ScreenshotCli, EmptyViewsShowANoteAndBadSessionsFailClearly) {
  const auto dir = test::freshTempDir("screenshot_cli_errors");
  test::makeGuiTestSession(dir / "session", 2, 0);
  // Every view with nothing of its kind is drawn with the note the window shows (#18), exit 0.
  test::makeGuiTestSession(dir / "no_poses", 2, 0, [](session::Session& s) {
    for (auto& scan : s.scans) scan.odometry.reset();
    s.edges.clear();
  });
  struct Case {
    std::string session, view, note;
  };
  for (const Case& c : {Case{"session", "grid", "the session has no grid map yet (run the flatten step)"},
                        Case{"session", "plan", "the session has no plan yet (run the plan step)"},
                        Case{"session", "loops", "the session has no loop closures yet (run the loops step)"},
                        Case{"no_poses", "map", "no scan has a pose yet (run the odometry step)"},
                        Case{"no_poses", "graph", "the session has no pose-graph edges yet (run the odometry step)"}}) {
    SCOPED_TRACE(c.session + " " + c.view);
    const auto png = dir / (c.session + "-" + c.view + ".png");
    const auto run = test::runMapstation({"--screenshot", png.string(), (dir / c.session).string(), "--view", c.view,
                                          "--size", "640x200"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_TRUE(contains(run.out, "note shown: " + c.note)) << run.out;
    EXPECT_EQ(pngSize(png), std::make_pair(640, 200));
    const NoteBand band = noteBand(png);
    EXPECT_GT(band.text, 60u) << "the note's letters";
    EXPECT_GT(band.box, 1000u) << "the note's box";
  }
  // A view with its content has no note there.
  auto run = test::runMapstation({"--screenshot", (dir / "m.png").string(), (dir / "session").string(), "--view", "map",
                                  "--size", "640x200"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(contains(run.out, "note shown")) << run.out;
  EXPECT_LT(noteBand(dir / "m.png").box, 1000u);
  // A grid map the session names that cannot be read: exit 1, the message says why, no picture.
  test::makeGuiTestSession(dir / "bad_grid", 2, 0, [&dir](session::Session& s) {
    std::ofstream(dir / "bad_grid" / "grid.yaml") << "this is not a map: [\n";
    s.grid_map = "grid.yaml";
  });
  run = test::runMapstation({"--screenshot", (dir / "g.png").string(), (dir / "bad_grid").string(), "--view", "grid"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(contains(run.err, "grid")) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "g.png"));
  run = test::runMapstation({"--screenshot", (dir / "x.png").string(), (dir / "missing").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(contains(run.err, "missing")) << run.err;
  run = test::runMapstation({"--screenshot", (dir / "x.png").string(), (dir / "session").string(), "--view", "sideways"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(contains(run.err, "unknown view")) << run.err;
  run = test::runMapstation({"--screenshot", (dir / "x.png").string(), (dir / "session").string(), "--size", "big"});
  EXPECT_EQ(run.exit_code, 2);
}

// Clears DISPLAY and WAYLAND_DISPLAY for the scope (runMapstation's child inherits the
// environment), so the no-display path runs on a desktop or under Xvfb too, then restores them.
class NoDisplay {
 public:
  NoDisplay() {
    for (const char* name : kNames) {
      const char* value = std::getenv(name);
      saved_.emplace_back(name, value ? std::optional<std::string>(value) : std::nullopt);
      ::unsetenv(name);
    }
  }
  ~NoDisplay() {
    for (const auto& [name, value] : saved_)
      if (value) ::setenv(name.c_str(), value->c_str(), 1);
  }

 private:
  static constexpr const char* kNames[] = {"DISPLAY", "WAYLAND_DISPLAY"};
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

TEST(GuiCli, WithoutADisplayTheGuiSaysSo) {
  const NoDisplay no_display;
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const auto run = test::runMapstation({});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(contains(run.err, "no display")) << run.err;
  const auto demo = test::runMapstation({"--demo"});
  EXPECT_EQ(demo.exit_code, 1);
  EXPECT_TRUE(contains(demo.err, "no display")) << demo.err;
}

}  // namespace
}  // namespace mapstation
