// The session's commands: the general patch of the pipeline steps and the operator's loop edits.
// Each keeps what it overwrote so revert restores the session exactly, and bumps the revision of
// every part it touches on apply and on revert (revisions only grow, so views always notice).
#include <algorithm>
#include <stdexcept>
#include <utility>

#include "mapstation/session/command.hpp"

namespace mapstation::session {
namespace {

void requireScan(const Session& s, ScanId id, const std::string& what) {
  if (!s.findScan(id)) throw std::invalid_argument(what + ": unknown scan id " + std::to_string(id));
}

void checkPatchFits(const Session& s, const SessionPatch& p) {
  for (const auto& [set, poses] : p.poses) {
    for (const auto& entry : poses) requireScan(s, entry.first, std::string(poseSetName(set)) + " pose");
  }
  if (p.edges) {
    for (const auto& e : *p.edges) {
      requireScan(s, e.from, "edge");
      requireScan(s, e.to, "edge");
    }
  }
  if (p.loop_closures) {
    std::vector<LoopId> ids;
    for (const auto& l : *p.loop_closures) {
      requireScan(s, l.from, "loop " + std::to_string(l.id));
      requireScan(s, l.to, "loop " + std::to_string(l.id));
      ids.push_back(l.id);
    }
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) {
      throw std::invalid_argument("loop closures of the patch have duplicate ids");
    }
  }
}

// Writes the parts set in `values` into `s`; when `previous` is given, it receives the values that
// were there, in the same shape, so that writing `previous` back undoes this write.
void writePatch(Session& s, const SessionPatch& values, SessionPatch* previous) {
  for (const auto& [set, poses] : values.poses) {
    for (const auto& [id, pose] : poses) {
      std::optional<Pose3>& slot = s.findScan(id)->pose(set);
      if (previous) previous->poses[set][id] = slot;
      slot = pose;
    }
  }
  if (!values.poses.empty()) ++s.revisions.poses;
  if (values.edges) {
    if (previous) previous->edges = s.edges;
    s.edges = *values.edges;
    ++s.revisions.edges;
  }
  if (values.loop_closures) {
    if (previous) previous->loop_closures = s.loop_closures;
    s.loop_closures = *values.loop_closures;
    ++s.revisions.loops;
  }
  if (values.grid_map) {
    if (previous) previous->grid_map = s.grid_map, previous->grid_data = s.grid_data;
    s.grid_map = *values.grid_map;
    s.grid_data = values.grid_data;
    ++s.revisions.grid;
  }
  if (values.plan) {
    if (previous) previous->plan = s.plan, previous->plan_data = s.plan_data;
    s.plan = *values.plan;
    s.plan_data = values.plan_data;
    ++s.revisions.plan;
  }
  if (!values.settings.empty()) {
    if (!s.settings.is_object()) s.settings = nlohmann::json::object();
    for (const auto& [key, value] : values.settings) {
      const auto it = s.settings.find(key);
      if (previous) previous->settings[key] = it == s.settings.end() ? nlohmann::json(nullptr) : *it;
      if (value.is_null()) s.settings.erase(key);
      else s.settings[key] = value;
    }
    ++s.revisions.settings;
  }
}

class PatchCommand : public Command {
 public:
  PatchCommand(std::string label, SessionPatch patch) : label_(std::move(label)), patch_(std::move(patch)) {}

  void apply(Session& s) override {
    checkPatchFits(s, patch_);
    SessionPatch previous;
    writePatch(s, patch_, &previous);
    previous_ = std::move(previous);
  }
  void revert(Session& s) override {
    if (!previous_) throw std::logic_error("revert of '" + label_ + "' before apply");
    writePatch(s, *previous_, nullptr);
    previous_.reset();
  }
  std::string label() const override { return label_; }

 private:
  std::string label_;
  SessionPatch patch_;
  std::optional<SessionPatch> previous_;  // set while applied
};

LoopClosure& requireLoop(Session& s, LoopId id) {
  LoopClosure* l = s.findLoop(id);
  if (!l) throw std::invalid_argument("unknown loop id " + std::to_string(id));
  return *l;
}

class SetLoopStatusCommand : public Command {
 public:
  SetLoopStatusCommand(LoopId id, LoopStatus status) : id_(id), status_(status) {}

  void apply(Session& s) override {
    LoopClosure& l = requireLoop(s, id_);
    previous_ = l.status;
    l.status = status_;
    ++s.revisions.loops;
  }
  void revert(Session& s) override {
    if (!previous_) throw std::logic_error("revert of '" + label() + "' before apply");
    requireLoop(s, id_).status = *previous_;
    previous_.reset();
    ++s.revisions.loops;
  }
  std::string label() const override {
    switch (status_) {
      case LoopStatus::Accepted: return "accept loop " + std::to_string(id_);
      case LoopStatus::Rejected: return "reject loop " + std::to_string(id_);
      case LoopStatus::Proposed: break;
    }
    return "mark loop " + std::to_string(id_) + " proposed";
  }

 private:
  LoopId id_;
  LoopStatus status_;
  std::optional<LoopStatus> previous_;
};

class AddLoopCommand : public Command {
 public:
  explicit AddLoopCommand(LoopClosure loop) : loop_(std::move(loop)) {}

  void apply(Session& s) override {
    requireScan(s, loop_.from, "new loop");
    requireScan(s, loop_.to, "new loop");
    // The id is chosen once, so a redo brings back the same loop that views and later commands
    // (status changes pushed after it) refer to.
    if (!id_assigned_) {
      loop_.id = s.nextLoopId();
      id_assigned_ = true;
    } else if (s.findLoop(loop_.id)) {
      throw std::logic_error("add loop: id " + std::to_string(loop_.id) + " is taken");
    }
    s.loop_closures.push_back(loop_);
    ++s.revisions.loops;
  }
  void revert(Session& s) override {
    auto& loops = s.loop_closures;
    const auto it = std::find_if(loops.begin(), loops.end(), [&](const LoopClosure& l) { return l.id == loop_.id; });
    if (!id_assigned_ || it == loops.end()) throw std::logic_error("revert of '" + label() + "' before apply");
    loops.erase(it);
    ++s.revisions.loops;
  }
  std::string label() const override {
    return "add loop " + std::to_string(loop_.from) + "-" + std::to_string(loop_.to);
  }

 private:
  LoopClosure loop_;
  bool id_assigned_ = false;
};

class RemoveLoopCommand : public Command {
 public:
  explicit RemoveLoopCommand(LoopId id) : id_(id) {}

  void apply(Session& s) override {
    auto& loops = s.loop_closures;
    const auto it = std::find_if(loops.begin(), loops.end(), [&](const LoopClosure& l) { return l.id == id_; });
    if (it == loops.end()) throw std::invalid_argument("unknown loop id " + std::to_string(id_));
    removed_ = *it;
    index_ = static_cast<std::size_t>(it - loops.begin());
    loops.erase(it);
    ++s.revisions.loops;
  }
  void revert(Session& s) override {
    if (!removed_) throw std::logic_error("revert of '" + label() + "' before apply");
    auto& loops = s.loop_closures;
    // Back at its old index, so the list (and anything shown by position) is exactly as before.
    loops.insert(loops.begin() + static_cast<std::ptrdiff_t>(std::min(index_, loops.size())), *removed_);
    removed_.reset();
    ++s.revisions.loops;
  }
  std::string label() const override { return "remove loop " + std::to_string(id_); }

 private:
  LoopId id_;
  std::optional<LoopClosure> removed_;
  std::size_t index_ = 0;
};

}  // namespace

std::unique_ptr<Command> makePatchCommand(std::string label, SessionPatch patch) {
  return std::make_unique<PatchCommand>(std::move(label), std::move(patch));
}

std::unique_ptr<Command> makeSetLoopStatusCommand(LoopId id, LoopStatus status) {
  return std::make_unique<SetLoopStatusCommand>(id, status);
}

std::unique_ptr<Command> makeAddLoopCommand(LoopClosure loop) {
  return std::make_unique<AddLoopCommand>(std::move(loop));
}

std::unique_ptr<Command> makeRemoveLoopCommand(LoopId id) { return std::make_unique<RemoveLoopCommand>(id); }

}  // namespace mapstation::session
