// Commands: apply then revert restores the session exactly, and both bump the matching
// revision counters; the CommandStack's undo/redo and clean position.
#include <gtest/gtest.h>

#include <stdexcept>

#include "mapstation/session/command.hpp"
#include "session_fixtures.hpp"

namespace mapstation::session {
namespace {

// Compares everything that is stored (toJson covers every persistent field).
void expectSameContent(const Session& a, const Session& b) { EXPECT_EQ(toJson(a), toJson(b)); }

TEST(PatchCommand, AppliesEveryPartAndRevertsExactly) {
  Session s = test::fullSession();
  const Session original = s;
  SessionPatch patch;
  patch.poses[PoseSet::Optimized][10] = test::samplePose(2.0, 3.0);  // was absent
  patch.poses[PoseSet::Optimized][13] = std::nullopt;                // clears a pose
  patch.poses[PoseSet::Initial][11] = test::samplePose(-1.0, 1.0);   // replaces one
  patch.edges = std::vector<PoseGraphEdge>{{12, 13, test::samplePose(0.2, 0.1), test::sampleInformation(5.0), "loop"}};
  patch.loop_closures = std::vector<LoopClosure>{};
  patch.grid_map = "maps/new.yaml";
  patch.plan = "";
  patch.settings["odometry"] = {{"voxel_size", 0.25}};  // replaced
  patch.settings["posegraph"] = nullptr;                // removed
  patch.settings["ndt"] = {{"resolution", 1.0}};        // added
  auto command = makePatchCommand("pose graph", patch);
  EXPECT_EQ(command->label(), "pose graph");

  command->apply(s);
  EXPECT_EQ(s.findScan(10)->optimized->matrix(), test::samplePose(2.0, 3.0).matrix());
  EXPECT_FALSE(s.findScan(13)->optimized.has_value());
  EXPECT_EQ(s.findScan(11)->initial->matrix(), test::samplePose(-1.0, 1.0).matrix());
  EXPECT_EQ(s.findScan(12)->optimized->matrix(), original.findScan(12)->optimized->matrix());  // untouched
  ASSERT_EQ(s.edges.size(), 1u);
  EXPECT_EQ(s.edges[0].kind, "loop");
  EXPECT_TRUE(s.loop_closures.empty());
  EXPECT_EQ(s.grid_map, "maps/new.yaml");
  EXPECT_EQ(s.plan, "");
  EXPECT_EQ(s.settings["odometry"]["voxel_size"], 0.25);
  EXPECT_FALSE(s.settings.contains("posegraph"));
  EXPECT_EQ(s.settings["ndt"]["resolution"], 1.0);
  const Revisions r = s.revisions;
  EXPECT_EQ(r.poses, 1u);
  EXPECT_EQ(r.edges, 1u);
  EXPECT_EQ(r.loops, 1u);
  EXPECT_EQ(r.grid, 1u);
  EXPECT_EQ(r.plan, 1u);
  EXPECT_EQ(r.settings, 1u);
  EXPECT_EQ(r.scans, 0u);

  command->revert(s);
  expectSameContent(s, original);
  EXPECT_EQ(s.revisions.poses, 2u);  // revisions only grow, so views re-upload after an undo too
  EXPECT_EQ(s.revisions.edges, 2u);
  EXPECT_EQ(s.revisions.settings, 2u);

  command->apply(s);  // redo gives the same result again
  EXPECT_EQ(s.findScan(10)->optimized->matrix(), test::samplePose(2.0, 3.0).matrix());
  EXPECT_EQ(s.revisions.poses, 3u);
}

TEST(PatchCommand, OnlyTouchesAndBumpsThePartsThatAreSet) {
  Session s = test::fullSession();
  const Session original = s;
  SessionPatch patch;
  patch.plan = "plans/p2.csv";
  auto command = makePatchCommand("plan", patch);
  command->apply(s);
  EXPECT_EQ(s.plan, "plans/p2.csv");
  EXPECT_EQ(s.revisions.plan, 1u);
  EXPECT_EQ(s.revisions.poses + s.revisions.edges + s.revisions.loops + s.revisions.grid + s.revisions.settings, 0u);
  command->revert(s);
  expectSameContent(s, original);
}

TEST(PatchCommand, RefusesUnknownScansWithoutChangingAnything) {
  Session s = test::fullSession();
  const Session original = s;
  SessionPatch patch;
  patch.grid_map = "maps/x.yaml";
  patch.poses[PoseSet::Refined][99] = Pose3::Identity();
  auto command = makePatchCommand("bad", patch);
  EXPECT_THROW(command->apply(s), std::invalid_argument);
  expectSameContent(s, original);
  EXPECT_EQ(s.revisions.grid, 0u);
  EXPECT_THROW(command->revert(s), std::logic_error);  // nothing to revert

  SessionPatch bad_edge;
  bad_edge.edges = std::vector<PoseGraphEdge>{{10, 55, Pose3::Identity(), Matrix6d::Identity(), "odometry"}};
  EXPECT_THROW(makePatchCommand("bad edge", bad_edge)->apply(s), std::invalid_argument);
  expectSameContent(s, original);
}

TEST(LoopCommands, SetStatusAppliesAndReverts) {
  Session s = test::fullSession();
  auto accept = makeSetLoopStatusCommand(8, LoopStatus::Accepted);
  EXPECT_EQ(accept->label(), "accept loop 8");
  EXPECT_EQ(makeSetLoopStatusCommand(8, LoopStatus::Rejected)->label(), "reject loop 8");
  accept->apply(s);
  EXPECT_EQ(s.findLoop(8)->status, LoopStatus::Accepted);
  EXPECT_EQ(s.countLoops(LoopStatus::Accepted), 2u);
  EXPECT_EQ(s.revisions.loops, 1u);
  accept->revert(s);
  EXPECT_EQ(s.findLoop(8)->status, LoopStatus::Proposed);
  EXPECT_EQ(s.revisions.loops, 2u);
  EXPECT_THROW(makeSetLoopStatusCommand(1234, LoopStatus::Accepted)->apply(s), std::invalid_argument);
}

TEST(LoopCommands, AddAssignsTheNextIdOnceAndRevertRemovesIt) {
  Session s = test::fullSession();
  const Session original = s;
  LoopClosure loop;
  loop.id = 1;  // ignored: the command assigns it
  loop.from = 12;
  loop.to = 13;
  loop.origin = LoopOrigin::Manual;
  auto add = makeAddLoopCommand(loop);
  EXPECT_EQ(add->label(), "add loop 12-13");
  add->apply(s);
  ASSERT_EQ(s.loop_closures.size(), 4u);
  EXPECT_EQ(s.loop_closures.back().id, 9);  // max id 8 + 1
  EXPECT_EQ(s.revisions.loops, 1u);
  add->revert(s);
  expectSameContent(s, original);
  add->apply(s);  // redo: the same id again
  EXPECT_EQ(s.loop_closures.back().id, 9);
  LoopClosure unknown_scan;
  unknown_scan.from = 10;
  unknown_scan.to = 99;
  EXPECT_THROW(makeAddLoopCommand(unknown_scan)->apply(s), std::invalid_argument);
}

TEST(LoopCommands, RemoveRevertsToTheSamePlaceInTheList) {
  Session s = test::fullSession();
  const Session original = s;
  auto remove = makeRemoveLoopCommand(7);  // the middle one of 3, 7, 8
  EXPECT_EQ(remove->label(), "remove loop 7");
  remove->apply(s);
  EXPECT_EQ(s.findLoop(7), nullptr);
  EXPECT_EQ(s.loop_closures.size(), 2u);
  remove->revert(s);
  expectSameContent(s, original);
  EXPECT_EQ(s.loop_closures[1].id, 7);
  EXPECT_EQ(s.revisions.loops, 2u);
  EXPECT_THROW(makeRemoveLoopCommand(70)->apply(s), std::invalid_argument);
}

TEST(CommandStack, UndoRedoWalkTheHistoryWithLabels) {
  Session s = test::fullSession();
  const Session original = s;
  CommandStack stack;
  EXPECT_FALSE(stack.canUndo());
  EXPECT_EQ(stack.undoLabel(), "");
  stack.undo(s);  // nothing to undo: no change
  expectSameContent(s, original);

  stack.push(s, makeSetLoopStatusCommand(8, LoopStatus::Accepted));
  stack.push(s, makeRemoveLoopCommand(3));
  SessionPatch patch;
  patch.grid_map = "maps/g.yaml";
  stack.push(s, makePatchCommand("flatten", patch));
  const Session after_all = s;
  EXPECT_EQ(stack.size(), 3u);
  EXPECT_EQ(stack.position(), 3u);
  EXPECT_EQ(stack.undoLabel(), "flatten");
  EXPECT_FALSE(stack.canRedo());

  stack.undo(s);
  stack.undo(s);
  EXPECT_EQ(stack.undoLabel(), "accept loop 8");
  EXPECT_EQ(stack.redoLabel(), "remove loop 3");
  stack.undo(s);
  expectSameContent(s, original);
  EXPECT_FALSE(stack.canUndo());
  stack.redo(s);
  stack.redo(s);
  stack.redo(s);
  expectSameContent(s, after_all);
  stack.redo(s);  // nothing to redo
  EXPECT_EQ(stack.position(), 3u);
}

TEST(CommandStack, CleanIndexFollowsSavesAndIsLostWhenItsRedoTailIsDropped) {
  Session s = test::fullSession();
  CommandStack stack;
  EXPECT_TRUE(stack.isClean());
  stack.push(s, makeSetLoopStatusCommand(8, LoopStatus::Accepted));
  EXPECT_FALSE(stack.isClean());
  stack.undo(s);
  EXPECT_TRUE(stack.isClean());  // back at the saved state
  stack.redo(s);
  stack.markClean();  // saved after the first command
  stack.push(s, makeSetLoopStatusCommand(7, LoopStatus::Accepted));
  EXPECT_FALSE(stack.isClean());
  stack.undo(s);
  EXPECT_TRUE(stack.isClean());
  stack.undo(s);
  EXPECT_FALSE(stack.isClean());
  // A new command here drops the redo tail that held the saved state: never clean again.
  stack.push(s, makeSetLoopStatusCommand(3, LoopStatus::Rejected));
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_FALSE(stack.canRedo());
  stack.undo(s);
  EXPECT_FALSE(stack.isClean());
  stack.redo(s);
  EXPECT_FALSE(stack.isClean());
  stack.markClean();
  EXPECT_TRUE(stack.isClean());
}

TEST(CommandStack, ACommandThatFailsIsNotPushed) {
  Session s = test::fullSession();
  CommandStack stack;
  stack.push(s, makeSetLoopStatusCommand(8, LoopStatus::Accepted));
  EXPECT_THROW(stack.push(s, makeRemoveLoopCommand(404)), std::invalid_argument);
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_EQ(stack.undoLabel(), "accept loop 8");
}

}  // namespace
}  // namespace mapstation::session
