// The GUI driven without a window: ImGui 1.86 synthetic input (io.MousePos, io.MouseDown[],
// io.KeysDown[]) over frames rendered into an OSMesa buffer.
#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key numbers (the headless platform maps keys like the GLFW backend)

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/pick_id.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

using session::LoopStatus;

using Driver = test::GuiTestDriver;

TEST(GuiInteraction, SelectAcceptUndoRedoALoop) {
  const auto dir = test::freshTempDir("gui_accept");
  test::makeGuiTestSession(dir, 4, 2);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  EXPECT_EQ(d.app->clouds().size(), 4u);
  EXPECT_GT(d.app->lastFrame().points_drawn, 0u);

  d.click("loops/row/2");
  ASSERT_TRUE(d.app->state().selected_loop.has_value());
  EXPECT_EQ(*d.app->state().selected_loop, 2);
  d.click("loops/accept");
  EXPECT_EQ(d.app->session().findLoop(2)->status, LoopStatus::Accepted);
  EXPECT_EQ(d.app->session().findLoop(1)->status, LoopStatus::Proposed);
  EXPECT_FALSE(d.app->stack().isClean());

  d.key(GLFW_KEY_Z, /*ctrl=*/true);
  EXPECT_EQ(d.app->session().findLoop(2)->status, LoopStatus::Proposed);
  EXPECT_TRUE(d.app->stack().isClean());
  d.key(GLFW_KEY_Z, /*ctrl=*/true, /*shift=*/true);
  EXPECT_EQ(d.app->session().findLoop(2)->status, LoopStatus::Accepted);

  // Reject through the button, then save and read back from disk.
  d.click("loops/reject");
  EXPECT_EQ(d.app->session().findLoop(2)->status, LoopStatus::Rejected);
  d.key(GLFW_KEY_S, /*ctrl=*/true);
  EXPECT_TRUE(d.app->stack().isClean());
  EXPECT_EQ(session::loadSession(dir).findLoop(2)->status, LoopStatus::Rejected);
}

TEST(GuiInteraction, SelectingALoopColoursItsTwoScans) {
  const auto dir = test::freshTempDir("gui_select_colours");
  test::makeGuiTestSession(dir, 4, 1);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  d.frames(1);
  const auto image = d.app->renderer().readColor();
  std::size_t magenta = 0, cyan = 0;
  for (std::size_t i = 0; i + 3 < image.size(); i += 4) {
    const Rgba c = {image[i], image[i + 1], image[i + 2], image[i + 3]};
    magenta += c == palette::kSelectionFrom;
    cyan += c == palette::kSelectionTo;
  }
  EXPECT_GT(magenta, 50u);
  EXPECT_GT(cyan, 50u);
}

TEST(GuiInteraction, AddLoopByPickingTwoScans) {
  const auto dir = test::freshTempDir("gui_add_loop");
  test::makeGuiTestSession(dir, 4, 0);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.app->state().view = View::Graph;  // vertices as markers: easy targets
  d.app->state().request_frame = true;
  d.waitForClouds();
  d.click("loops/add");
  EXPECT_TRUE(d.app->state().adding_loop);
  // Find two scans' pixels through the pick buffer.
  const Renderer& r = d.app->renderer();
  std::vector<std::pair<session::ScanId, ImVec2>> found;
  for (int y = 0; y < r.height() && found.size() < 2; y += 3) {
    for (int x = 420; x < r.width() && found.size() < 2; x += 3) {  // right of the panel
      const Pick p = r.pick(x, y);
      if ((p.kind == PickKind::Vertex || p.kind == PickKind::Scan) && (found.empty() || found[0].first != p.id) &&
          y < r.height() - 160) {
        found.push_back({p.id, ImVec2(static_cast<float>(x), static_cast<float>(y))});
      }
    }
  }
  ASSERT_EQ(found.size(), 2u);
  d.clickAt(found[0].second);
  d.clickAt(found[1].second);
  ASSERT_EQ(d.app->session().loop_closures.size(), 1u);
  const auto& loop = d.app->session().loop_closures.front();
  EXPECT_EQ(loop.origin, session::LoopOrigin::Manual);
  EXPECT_EQ(loop.status, LoopStatus::Proposed);
  // The measurement is the pair at the current estimate.
  const auto a = d.app->session().findScan(loop.from)->bestPose();
  const auto b = d.app->session().findScan(loop.to)->bestPose();
  EXPECT_TRUE(loop.measurement.isApprox(a->inverse() * *b, 1e-9));
  d.key(GLFW_KEY_Z, true);
  EXPECT_TRUE(d.app->session().loop_closures.empty());
}

// A step that takes a while and reports as it goes; it moves every pose 1 m up. Names only
// otherwise: the other steps say "not implemented yet".
pipeline::StepRegistry slowRegistry() {
  return test::withSlowOdometry(pipeline::StepRegistry(pipeline::canonicalStepNames()));
}

TEST(GuiInteraction, JobProgressAdvancesWhileFramesKeepComing) {
  const auto dir = test::freshTempDir("gui_job");
  test::makeGuiTestSession(dir, 3, 0);
  Driver d(test::guiTestPipeline(slowRegistry()));
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  // Steps without an implementation say so instead of offering Run.
  EXPECT_FALSE(d.app->jobs().pipeline().registry().isImplemented("posegraph"));
  EXPECT_EQ(d.app->jobs().start("posegraph", d.app->session()), "step posegraph is not implemented yet");

  ASSERT_EQ(d.app->jobs().start("odometry", d.app->session()), "");
  std::vector<double> fractions;
  int frames_while_running = 0;
  for (int i = 0; i < 2000 && d.app->jobs().running(); ++i) {
    d.app->frame();
    ++frames_while_running;
    fractions.push_back(d.app->jobs().progress().fraction);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  d.frames(2);  // the UI thread takes the result and pushes its command
  EXPECT_GT(frames_while_running, 5);
  ASSERT_GE(fractions.size(), 2u);
  EXPECT_GT(fractions.back(), fractions.front());
  EXPECT_NEAR(d.app->session().scans[0].odometry->translation().z(), 1.5, 1e-12);
  EXPECT_EQ(d.app->stack().undoLabel(), "odometry");
  d.key(GLFW_KEY_Z, true);
  EXPECT_NEAR(d.app->session().scans[0].odometry->translation().z(), 0.5, 1e-12);
}

TEST(GuiInteraction, ACancelledJobChangesNothing) {
  const auto dir = test::freshTempDir("gui_job_cancel");
  test::makeGuiTestSession(dir, 3, 1);
  Driver d(test::guiTestPipeline(slowRegistry()));
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  ASSERT_EQ(d.app->jobs().start("odometry", d.app->session()), "");
  d.frames(2);
  d.click("job/cancel");
  d.app->jobs().wait();
  d.frames(2);
  EXPECT_NEAR(d.app->session().scans[0].odometry->translation().z(), 0.5, 1e-12);
  EXPECT_FALSE(d.app->stack().canUndo());

  // An edit while a job runs would make its result stale: the loop buttons wait for the job
  // (gui_controls_tests), and the refusal itself is tested there on the JobRunner.
}

TEST(GuiInteraction, AlignReRegistersTheSelectedPair) {
  const auto dir = test::freshTempDir("gui_align");
  // Every scan sees the same room in its own frame, so the true T_from_to between any two scan
  // clouds is the identity; the loop starts 20 cm and a few degrees off.
  session::Pose3 guess = session::Pose3::Identity();
  guess.translation() = Eigen::Vector3d(0.2, -0.1, 0.05);
  guess.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  test::makeGuiTestSession(dir, 3, 1, [&guess](session::Session& s) { s.loop_closures[0].measurement = guess; });
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.waitForClouds();
  d.click("loops/row/1");
  d.click("loops/align");
  for (int i = 0; i < 3000 && d.app->session().findLoop(1)->measurement.isApprox(guess); ++i) {
    d.app->frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto& m = d.app->session().findLoop(1)->measurement;
  EXPECT_LT(m.translation().norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(m.linear()).angle(), 0.005);
  EXPECT_EQ(d.app->stack().undoLabel(), "align loop 1");
  d.key(GLFW_KEY_Z, true);
  EXPECT_TRUE(d.app->session().findLoop(1)->measurement.isApprox(guess));
}

TEST(GuiInteraction, AlignIsAStepRunOnDemandOnly) {
  const pipeline::StepRegistry registry = pipeline::StepRegistry::standard();
  EXPECT_TRUE(registry.isImplemented("align"));
  EXPECT_EQ(registry.names(), pipeline::canonicalStepNames()) << "--batch and 'every step' never run align";
  EXPECT_THROW(registry.parseStepList("align"), pipeline::UnknownStepError);
  EXPECT_THROW(registry.create("align", nlohmann::json::object()), std::invalid_argument);  // which loop?
  EXPECT_THROW(registry.create("align", {{"loop", 1}, {"voxel", 2}}), std::invalid_argument);
  EXPECT_EQ(registry.create("align", {{"loop", 3}})->options(), (nlohmann::json{{"loop", 3}}));
  // Through the JobRunner: a loop the session does not have fails the job and changes nothing.
  const auto dir = test::freshTempDir("gui_align_unknown");
  session::Session s = test::makeGuiTestSession(dir, 2, 1);
  JobRunner jobs(test::guiTestPipeline());
  ASSERT_EQ(jobs.start("align", s, {{"loop", 99}}), "");
  jobs.wait();
  auto finished = jobs.takeFinished();
  ASSERT_TRUE(finished.has_value());
  EXPECT_EQ(finished->outcome.status, pipeline::StepStatus::Failed);
  EXPECT_NE(finished->outcome.message.find("no loop 99"), std::string::npos) << finished->outcome.message;
  EXPECT_EQ(finished->command, nullptr);
}

TEST(GuiInteraction, ParameterEditsAreUndoable) {
  const auto dir = test::freshTempDir("gui_params");
  test::makeGuiTestSession(dir, 2, 0);
  Driver d;
  ASSERT_TRUE(d.app->openSession(dir));
  d.frames(1);
  // The loops section is open by default; its parameters apply through a patch command.
  d.app->state().options_text["loops"] = "{\"not_an_option_of_any_step\": 1}";
  d.click("loops/apply");
  if (d.app->jobs().pipeline().registry().isImplemented("loops")) {
    // A real loops step refuses the unknown key: nothing is pushed.
    EXPECT_TRUE(d.app->state().options_error.count("loops"));
    EXPECT_FALSE(d.app->stack().canUndo());
  } else {
    EXPECT_EQ(d.app->session().settings["loops"]["not_an_option_of_any_step"], 1);
    d.key(GLFW_KEY_Z, true);
    EXPECT_FALSE(d.app->session().settings.contains("loops"));
  }
}

}  // namespace
}  // namespace mapstation::gui
