// A long randomized interaction through the GUI test driver (issue #18's crash hunt): clicks on
// every recorded widget of the panels, key taps (views, top view, frame, accept / reject, undo /
// redo, Esc, F1), wheel and drags in the 3D view, clicks that pick, jobs started and cancelled,
// Align, parameter edits, session reopened. A fixed seed replays the same run. After every action
// the session must hold together (unique loop ids, every loop naming known scans); at the end,
// undoing everything since the last open gives back the session as it was opened.
//
// MAPSTATION_SOAK_ACTIONS sets the length (default 400, the CI size) and MAPSTATION_SOAK_SEED the
// seed (default 1; it fixes the actions, while when a job ends depends on the machine); run it
// under the sanitizer build for the long runs.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using Driver = test::GuiTestDriver;

// A fake odometry of ~0.3 s that moves every pose 1 cm up: a job to start, cancel and refuse.
pipeline::StepRegistry soakRegistry() {
  return test::withSlowOdometry(pipeline::StepRegistry::standard(), test::SlowOdometry{20, 15, 0.01});
}

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// What must hold after every action.
void expectConsistent(const session::Session& s, int action) {
  std::set<session::LoopId> ids;
  for (const auto& loop : s.loop_closures) {
    EXPECT_TRUE(ids.insert(loop.id).second) << "action " << action << ": loop id " << loop.id << " twice";
    EXPECT_NE(s.findScan(loop.from), nullptr) << "action " << action << ": loop " << loop.id;
    EXPECT_NE(s.findScan(loop.to), nullptr) << "action " << action << ": loop " << loop.id;
  }
}

// The parts of a session the actions can change, as text (the comparison at the end).
std::string fingerprint(const session::Session& s) {
  std::string text;
  for (const auto& loop : s.loop_closures) {
    text += std::to_string(loop.id) + ":" + std::to_string(static_cast<int>(loop.status)) + ":" +
            std::to_string(loop.measurement.translation().x()) + ";";
  }
  for (const auto& scan : s.scans) {
    if (scan.odometry) text += std::to_string(scan.odometry->translation().z()) + ",";
  }
  text += s.settings.dump();
  return text;
}

TEST(GuiSoak, RandomizedInteractionHoldsTogether) {
  const int actions = envInt("MAPSTATION_SOAK_ACTIONS", 400);
  const int seed = envInt("MAPSTATION_SOAK_SEED", 1);
  const auto dir = test::freshTempDir("gui_soak");
  test::makeGuiTestSession(dir, 5, 3);
  Driver d(test::guiTestPipeline(soakRegistry()));  // clicks where the widget was last drawn
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  std::string opened = fingerprint(d.app->session());
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  ImGuiIO& io = ImGui::GetIO();
  const float x0 = 420.f, x1 = Driver::kWidth - 20.f, y1 = Driver::kHeight - Driver::kLogHeight - 20.f;
  auto inView = [&] {
    return ImVec2(std::uniform_real_distribution<float>(x0, x1)(rng), std::uniform_real_distribution<float>(20.f, y1)(rng));
  };
  // Widgets worth clicking (prefixes of hit-box names); never quit, open or save.
  const std::vector<std::string> clickable = {"loops/", "session/undo", "session/redo", "session/scans", "session/scan/",
                                              "view/", "header/", "job/cancel", "odometry/run", "recover/later"};
  const int keys[] = {GLFW_KEY_1, GLFW_KEY_2, GLFW_KEY_3, GLFW_KEY_4, GLFW_KEY_5, GLFW_KEY_T,
                      GLFW_KEY_F, GLFW_KEY_A, GLFW_KEY_R, GLFW_KEY_ESCAPE, GLFW_KEY_F1};
  int reopened = 0, jobs_started = 0;
  for (int a = 0; a < actions; ++a) {
    switch (pick(10)) {
      case 0:
      case 1:
      case 2: {  // a widget the last frame drew
        std::vector<std::string> names;
        for (const auto& [name, box] : d.app->state().hit_boxes) {
          for (const auto& prefix : clickable) {
            if (name.rfind(prefix, 0) == 0 && name != "loops/apply") names.push_back(name);
          }
        }
        if (!names.empty()) d.click(names[static_cast<std::size_t>(pick(static_cast<int>(names.size())))]);
        break;
      }
      case 3: d.tap(keys[pick(static_cast<int>(std::size(keys)))]); break;
      case 4: d.tap(pick(2) ? GLFW_KEY_Z : GLFW_KEY_Y, /*ctrl=*/true); break;
      case 5: d.clickAt(inView()); break;  // a pick (or nothing)
      case 6: {  // wheel or drag in the view
        io.MousePos = inView();
        d.frame();
        if (pick(2)) {
          io.MouseWheel = pick(2) ? 1.f : -1.f;
          d.frame();
          io.MouseWheel = 0.f;
        } else {
          const int button = pick(3);
          io.MouseDown[button] = true;
          for (int i = 0; i < 4; ++i) {
            io.MousePos.x += 15.f;
            io.MousePos.y += 5.f;
            d.frame();
          }
          io.MouseDown[button] = false;
        }
        d.frame();
        break;
      }
      case 7:  // a job: started from the panel, sometimes cancelled at once
        if (d.app->jobs().start("odometry", d.app->session()).empty()) ++jobs_started;
        d.frames(2);
        if (pick(2)) d.click("job/cancel");
        break;
      case 8: d.frames(1 + pick(5)); break;  // time passes (jobs end, results are taken)
      case 9:
        if (pick(8) == 0 && !d.app->jobs().running()) {  // reopen: undo history starts again
          if (d.app->openSession(dir)) {
            ++reopened;
            d.waitForClouds();
            opened = fingerprint(d.app->session());
          }
        } else {
          d.frames(1);
        }
        break;
    }
    expectConsistent(d.app->session(), a);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "seed " << seed << " failed at action " << a << "\n";
      return;
    }
  }
  d.waitForJob();
  // Undo everything since the last open: the session as opened (the undo stack is whole).
  int undone = 0;
  for (; undone < 10000 && d.app->stack().canUndo(); ++undone) d.tap(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_GT(undone + reopened, 0) << "the run changed nothing: the actions do not reach the session";
  EXPECT_FALSE(d.app->stack().canUndo());
  EXPECT_EQ(fingerprint(d.app->session()), opened) << "seed " << seed;
  std::printf("[gui soak] seed %d: %d actions, %d jobs started, %d reopens, %d edits undone at the end\n", seed, actions,
              jobs_started, reopened, undone);
}

}  // namespace
}  // namespace mapstation::gui
