// The file dialog's window (file_dialog.hpp): path field with Parent and Go, recent folders, the
// listing, the filter and name field, and the button that chooses. Clicks are collected during
// the frame and acted on after the listing is drawn (entering a folder replaces the entries).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>
#include <optional>

#include "mapstation/gui/file_dialog.hpp"
#include "panel_widgets.hpp"

namespace mapstation::gui {
namespace {

std::string sizeText(std::uintmax_t bytes) {
  char text[32];
  if (bytes >= 1024ull * 1024ull) {
    std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  } else {
    std::snprintf(text, sizeof text, "%.1f kB", static_cast<double>(bytes) / 1024.0);
  }
  return text;
}

const char* chooseLabel(FileDialogMode mode) {
  switch (mode) {
    case FileDialogMode::PickFolder: return "Open";
    case FileDialogMode::SaveFolder: return "Save here";
    case FileDialogMode::SaveFile: return "Save";
  }
  return "OK";
}

}  // namespace

void drawFileDialog(FileDialog& d, PanelState& state) {
  if (!d.open) return;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(420.f, 40.f), ImGuiCond_Appearing);  // right of the main panel
  ImGui::SetNextWindowSize(ImVec2(std::max(300.f, std::min(720.f, io.DisplaySize.x - 430.f)), std::min(520.f, io.DisplaySize.y - 200.f)),
                           ImGuiCond_Appearing);
  ImGui::SetNextWindowFocus();  // above the panels while open
  ImGui::SetNextWindowBgAlpha(1.f);  // opaque: the listing must not show the 3D view through it
  const std::string title = d.title + "###filedialog";
  bool keep_open = true;
  if (!ImGui::Begin(title.c_str(), &keep_open, ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    d.open = keep_open;
    return;
  }
  {
    const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    state.hit_boxes["filedialog/window"] = {at.x, at.y, at.x + size.x, at.y + size.y};
  }
  bool go_parent = false, go_typed = false;
  std::optional<std::string> enter, recent;
  if (ImGui::Button("Parent")) go_parent = true;
  record(state, "filedialog/parent");
  tooltip("the folder above");
  ImGui::SameLine();
  const ImGuiStyle& style = ImGui::GetStyle();
  ImGui::SetNextItemWidth(-(ImGui::CalcTextSize("Go").x + 2.f * style.FramePadding.x + style.ItemSpacing.x));
  if (ImGui::InputText("##path", &d.path_text, ImGuiInputTextFlags_EnterReturnsTrue)) go_typed = true;
  record(state, "filedialog/path");
  tooltip("type a folder (or, when saving, a file) and press Enter");
  ImGui::SameLine();
  if (ImGui::Button("Go")) go_typed = true;
  record(state, "filedialog/go");
  if (!d.recent.empty()) {
    ImGui::SetNextItemWidth(-1.f);
    if (ImGui::BeginCombo("##recent", "recent folders")) {
      for (std::size_t i = 0; i < d.recent.size(); ++i) {
        if (ImGui::Selectable(d.recent[i].c_str())) recent = d.recent[i];
        record(state, "filedialog/recent/" + std::to_string(i));
      }
      ImGui::EndCombo();
    }
    record(state, "filedialog/recent");
  }
  if (!d.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", d.error.c_str());
  record(state, "filedialog/error");

  // The listing, above the footer (filter, name, buttons).
  const float footer = ImGui::GetFrameHeightWithSpacing() * 3.f + ImGui::GetTextLineHeightWithSpacing() * 2.f;
  ImGui::BeginChild("##listing", ImVec2(0, -footer), true);
  std::size_t shown = 0;
  for (const auto& e : d.entries) {
    if (!entryShown(d, e)) continue;
    ++shown;
    std::string label = e.is_folder ? "[folder]  " + e.name + "/" : "          " + e.name;
    if (e.is_session) label += "   (session)";
    const bool selected = !e.is_folder && e.name == d.name;
    if (ImGui::Selectable(label.c_str(), selected)) {
      if (e.is_folder) {
        enter = e.name;
      } else {
        d.name = e.name;
      }
    }
    record(state, "filedialog/entry/" + e.name);
    if (!e.is_folder) {
      ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 90.f);
      ImGui::TextDisabled("%s", sizeText(e.size).c_str());
    }
  }
  if (shown == 0) ImGui::TextDisabled(d.mode == FileDialogMode::SaveFile ? "(no folders or matching files)" : "(no folders)");
  ImGui::EndChild();

  if (d.mode == FileDialogMode::SaveFile && !d.extensions.empty()) {
    std::string current = d.filter < static_cast<int>(d.extensions.size()) ? "*" + d.extensions[static_cast<std::size_t>(d.filter)] : "all files";
    ImGui::SetNextItemWidth(160.f);
    if (ImGui::BeginCombo("filter", current.c_str())) {
      for (int i = 0; i <= static_cast<int>(d.extensions.size()); ++i) {
        const std::string label = i < static_cast<int>(d.extensions.size()) ? "*" + d.extensions[static_cast<std::size_t>(i)] : "all files";
        if (ImGui::Selectable(label.c_str(), i == d.filter)) d.filter = i;
        record(state, "filedialog/filter/" + label);
      }
      ImGui::EndCombo();
    }
    record(state, "filedialog/filter");
    ImGui::SameLine();
  }
  ImGui::Checkbox("hidden", &d.show_hidden);
  if (d.mode != FileDialogMode::PickFolder) {
    ImGui::SetNextItemWidth(-1.f);
    const char* hint = d.mode == FileDialogMode::SaveFile ? "file name" : "new folder (empty: this folder)";
    ImGui::InputTextWithHint("##name", hint, &d.name);
    record(state, "filedialog/name");
  }
  std::string why;
  const auto pending = pendingChoice(d, &why);
  if (pending) {
    std::error_code ec;
    const bool replaces = d.mode == FileDialogMode::SaveFile && std::filesystem::exists(*pending, ec);
    const bool has_session = d.mode == FileDialogMode::SaveFolder && std::filesystem::exists(*pending / "session.json", ec);
    const char* verb = d.mode == FileDialogMode::PickFolder ? "opens" : "writes";
    ImGui::TextWrapped("%s %s%s", verb, pending->string().c_str(),
                       replaces ? "  (replaces the existing file)" : has_session ? "  (replaces the session there)" : "");
  } else {
    ImGui::TextDisabled("%s", why.c_str());
  }
  record(state, "filedialog/pending");
  ImGui::BeginDisabled(!pending);
  if (ImGui::Button(chooseLabel(d.mode), ImVec2(100.f, 0))) choose(d);
  record(state, "filedialog/ok");
  ImGui::EndDisabled();
  if (!pending) tooltip(why.c_str());
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100.f, 0))) keep_open = false;
  record(state, "filedialog/cancel");
  ImGui::End();

  if (go_parent) goToParent(d);
  if (go_typed) goToTypedPath(d);
  if (enter) enterFolder(d, *enter);
  if (recent) navigateTo(d, *recent);
  if (!keep_open) d.open = false;
}

}  // namespace mapstation::gui
