// `mapstation --screenshot` end to end: a PNG for a view with something in it (the loops view
// without loops: with a note), a clear error and exit 1 for a bad session or an empty view, exit 2
// for bad usage.
#include <gtest/gtest.h>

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

TEST(ScreenshotCli, EmptyViewsAndBadSessionsFailClearly) {
  const auto dir = test::freshTempDir("screenshot_cli_errors");
  test::makeGuiTestSession(dir / "session", 2, 0);
  auto run = test::runMapstation({"--screenshot", (dir / "g.png").string(), (dir / "session").string(), "--view", "grid"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(contains(run.err, "no grid map yet")) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "g.png"));
  // The loops view without loop closures still shows the trajectory, with a note saying why.
  run = test::runMapstation({"--screenshot", (dir / "l.png").string(), (dir / "session").string(), "--view", "loops",
                             "--size", "320x200"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "note shown: the session has no loop closures yet")) << run.out;
  EXPECT_EQ(pngSize(dir / "l.png"), std::make_pair(320, 200));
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
