// The note a view shows when it has nothing of its kind to draw ("the session has no loop
// closures yet"), in the window and in `--screenshot`: text on a dark box at the top of the
// view's free area, drawn by ImGui over the 3D picture. `--screenshot` gets its legend here too.
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include "gl_functions.hpp"

#include <algorithm>

#include "mapstation/gui/panels.hpp"
#include "mapstation/gui/renderer.hpp"
#include "legend.hpp"
#include "window_pixels.hpp"

namespace mapstation::gui {

void drawEmptyViewNote(const std::string& note, const std::array<float, 4>& viewport) {
  if (note.empty()) return;
  const ImGuiIO& io = ImGui::GetIO();
  std::array<float, 4> r = viewport;
  if (r[2] <= r[0] || r[3] <= r[1]) r = {0.f, 0.f, io.DisplaySize.x, io.DisplaySize.y};
  const ImVec2 size = ImGui::CalcTextSize(note.c_str());
  // Near the top of the view: what there is to see (the trajectory) stays in sight.
  const ImVec2 at(0.5f * (r[0] + r[2] - size.x), r[1] + 24.f);
  ImDrawList* list = ImGui::GetBackgroundDrawList();  // over the 3D view, under the panels
  list->AddRectFilled(ImVec2(at.x - 10.f, at.y - 6.f), ImVec2(at.x + size.x + 10.f, at.y + size.y + 6.f),
                      IM_COL32(0, 0, 0, 170), 4.f);
  list->AddText(at, IM_COL32(235, 235, 235, 255), note.c_str());
}

std::vector<std::uint8_t> readWindowPixels(int w, int h, bool back_buffer) {
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(w) * h * 4), image(rows.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  if (back_buffer) glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * stride), stride,
                image.begin() + static_cast<std::ptrdiff_t>(y * stride));
  }
  for (std::size_t i = 3; i < image.size(); i += 4) image[i] = 255;  // the window has no transparency
  return image;
}

std::vector<std::uint8_t> renderWithNote(const Renderer& renderer, int w, int h, const std::string& note,
                                         const Legend* legend) {
  // A throwaway ImGui context of its own (the GUI's, if any, is put back after).
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGuiContext* context = ImGui::CreateContext();
  ImGui::SetCurrentContext(context);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
  io.DeltaTime = 1.0f / 30.0f;
  std::vector<std::uint8_t> pixels;
  if (ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    drawEmptyViewNote(note, {0.f, 0.f, io.DisplaySize.x, io.DisplaySize.y});
    if (legend) drawLegend(*legend, {0.f, 0.f, io.DisplaySize.x, io.DisplaySize.y});
    ImGui::Render();
    renderer.blitToDefaultFramebuffer(w, h);
    glViewport(0, 0, w, h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    pixels = readWindowPixels(w, h, false);
    ImGui_ImplOpenGL3_Shutdown();
  }
  ImGui::DestroyContext(context);
  ImGui::SetCurrentContext(previous);
  if (pixels.empty()) pixels = renderer.readColor();  // no backend: the view without its note and legend
  return pixels;
}

}  // namespace mapstation::gui
