// GuiApp's autosave and recovery. After state().autosave_seconds of unsaved edits a worker
// writes copies: the session to session.autosave.json (core/session) and an edited grid beside
// its map (<map stem>.autosave.yaml); session.json and the map stay as saved. Opening a session
// with an autosave asks Recover / Discard / Later (offerRecovery); Recover takes the session's
// autosave and pushes the grid's as one undoable edit, both unsaved until the operator saves.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "mapstation/gui/gui_app.hpp"
#include "mapstation/gui/map_editor.hpp"
#include "mapstation/session/autosave.hpp"

namespace mapstation::gui {
namespace {

// The grid's autosave beside the map: <map stem>.autosave.yaml (+ .autosave.pgm, .autosave.nogo.png);
// core/session's autosave holds session.json's content only, not the grid it names.
std::filesystem::path gridAutosaveYaml(const session::Session& s) {
  if (s.grid_map.empty() || s.folder.empty()) return {};
  const std::filesystem::path yaml = s.resolve(s.grid_map);
  return yaml.parent_path() / (yaml.stem().string() + ".autosave.yaml");
}

void removeGridAutosave(const std::filesystem::path& yaml) {
  if (yaml.empty()) return;
  std::error_code ec;
  std::filesystem::remove(yaml, ec);
  std::filesystem::remove(yaml.parent_path() / (yaml.stem().string() + ".pgm"), ec);
  std::filesystem::remove(mapping::noGoMaskPathFor(yaml), ec);
}

// "2024-05-01 14:03:59" in the local time zone, for the recovery prompt.
std::string localTime(std::int64_t unix_ms) {
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  localtime_r(&t, &tm);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &tm);
  return text;
}

}  // namespace

// A number that grows with every change to the session: the autosave writes when it moved.
std::uint64_t GuiApp::changeSerial() const {
  const auto& r = session_.revisions;
  return r.scans + r.poses + r.edges + r.loops + r.grid + r.plan + r.settings;  // each only grows
}

void GuiApp::discardAutosaves(const std::filesystem::path& folder) {
  autosaver_.wait();  // one being written would come back after the removal
  if (autosaver_.takeFinished()) autosave_result_.reset();
  try {
    session::discardAutosave(folder);
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Warning, std::string("cannot remove the autosave: ") + e.what());
  }
  if (folder == session_.folder) removeGridAutosave(gridAutosaveYaml(session_));
}

void GuiApp::autosaveTick() {
  if (autosaver_.takeFinished()) {
    autosaver_.wait();
    if (!autosaver_.error().empty()) {
      state_.addLog(LogLevel::Error, "autosave failed: " + autosaver_.error());
    } else if (autosave_result_) {
      state_.addLog(LogLevel::Info, "autosaved the unsaved changes to " + *autosave_result_ + " (session.json untouched)");
    }
  }
  if (!has_session_ || !state_.autosave || session_.folder.empty() || !hasUnsavedChanges() || editor_->stroking()) {
    if (!hasUnsavedChanges()) dirty_timing_ = false;
    return;
  }
  const std::uint64_t serial = changeSerial();
  if (serial == autosaved_serial_) return;  // nothing new since the last autosave
  const auto now = clock_();
  if (!dirty_timing_) {
    dirty_timing_ = true;
    dirty_since_ = now;
  }
  const auto due = std::chrono::duration<double>(std::max(0.f, state_.autosave_seconds));
  if (now - dirty_since_ < due || autosaver_.running()) return;
  // The worker writes copies: the operator goes on editing meanwhile.
  auto snapshot = std::make_shared<const session::Session>(session_);
  std::shared_ptr<mapping::GridDocument> grid;
  std::filesystem::path grid_yaml;
  if (const auto& doc = editor_->document(); doc && doc->modified) {
    grid = std::make_shared<mapping::GridDocument>(*doc);
    grid_yaml = gridAutosaveYaml(session_);
  }
  auto result = std::make_shared<std::string>();
  autosave_result_ = result;
  autosaver_.start("autosave", [snapshot, grid, grid_yaml, result](pipeline::Progress&) {
    session::writeAutosave(*snapshot);
    *result = (snapshot->folder / session::kAutosaveFileName).string();
    if (grid && !grid_yaml.empty()) {
      mapping::writeGridDocument(*grid, grid_yaml, /*keep_modified=*/true);
      *result += " and " + grid_yaml.string();
    }
  });
  autosaved_serial_ = serial;
  dirty_timing_ = false;
}

void GuiApp::offerRecovery() {
  const session::AutosaveInfo info = session::inspectAutosave(session_.folder);
  const std::filesystem::path grid_yaml = gridAutosaveYaml(session_);
  std::error_code ec;
  recover_grid_ = !grid_yaml.empty() && std::filesystem::exists(grid_yaml, ec);
  recover_session_ = info.state == session::AutosaveState::Recoverable || info.state == session::AutosaveState::Stale;
  std::string text;
  if (recover_session_) {
    text = "Unsaved changes of this session were autosaved at " + localTime(info.written_unix_ms) + " (" +
           std::to_string(info.scan_count) + " scans, " + std::to_string(info.loop_count) + " loops).";
    if (info.state == session::AutosaveState::Stale) text += "\nsession.json was saved again after them.";
  } else if (info.state == session::AutosaveState::Unreadable) {
    text = "The autosave cannot be read: " + info.problem;
    state_.addLog(LogLevel::Warning, text);
  }
  if (recover_grid_) {
    const auto grid_time = std::filesystem::last_write_time(grid_yaml, ec);
    const auto map_time = std::filesystem::last_write_time(session_.resolve(session_.grid_map), ec);
    text += std::string(text.empty() ? "" : "\n") + "Unsaved grid edits were autosaved to " + grid_yaml.filename().string() +
            (!ec && grid_time < map_time ? " (the map was saved again after them)." : ".");
  }
  if (text.empty()) return;
  state_.recover_possible = recover_session_ || recover_grid_;
  state_.recover_text = text + (state_.recover_possible ? "\nRecover them?" : "");
  state_.recover_prompt = true;
  state_.addLog(LogLevel::Info, std::string(recover_session_ ? "autosave of the session found" : "") +
                                    (recover_session_ && recover_grid_ ? " and " : "") +
                                    (recover_grid_ ? "grid autosave found (" + grid_yaml.filename().string() + ")" : "") +
                                    (state_.recover_possible ? ": Recover, Discard or Later" : ": Discard or Later"));
}

void GuiApp::recover() {
  const bool with_session = recover_session_, with_grid = recover_grid_;
  const std::filesystem::path folder = session_.folder;
  try {
    if (with_session) setSession(session::loadAutosave(folder));
    std::string what = with_session ? "the session's edits" : "";
    if (with_grid) {
      editor_->sync(session_, state_);
      const auto& doc = editor_->document();
      if (!doc) throw std::runtime_error("the grid map cannot be read, so its autosaved edits cannot be applied");
      const auto saved = mapping::loadGridDocument(gridAutosaveYaml(session_), session_.grid_map);
      mapping::GridDiff diff = mapping::diffLayers(doc->layers, saved->layers, "recover autosaved grid edits");
      const std::size_t n = diff.size();
      if (!diff.empty()) stack_.push(session_, mapping::makeGridEditCommand(doc, std::move(diff)));
      what += std::string(what.empty() ? "" : " and ") + std::to_string(n) + " grid cells";
    }
    recovered_unsaved_ = true;  // unsaved until the operator saves, even after an undo
    autosaved_serial_ = changeSerial();
    state_.addLog(LogLevel::Info, "recovered " + what + " from the autosave: save (Ctrl+S) to keep them");
  } catch (const std::exception& e) {
    state_.addLog(LogLevel::Error, std::string("recovery failed: ") + e.what());
  }
  recover_session_ = recover_grid_ = false;
}

}  // namespace mapstation::gui
