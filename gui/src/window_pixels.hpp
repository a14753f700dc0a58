#pragma once
// The picture of the window (the default framebuffer): what F12 saves and what a screenshot with
// a note reads back after ImGui drew over the 3D view.
#include <cstdint>
#include <vector>

namespace mapstation::gui {

// RGBA8, top row first, opaque. `back_buffer`: a double-buffered window (GLFW) is read from its
// back buffer, the one just drawn.
std::vector<std::uint8_t> readWindowPixels(int width, int height, bool back_buffer);

}  // namespace mapstation::gui

#include <string>

namespace mapstation::gui {

class Renderer;
struct Legend;

// The renderer's last frame with `note` (drawEmptyViewNote, none when empty) and `legend` (the
// colour legend, legend.hpp; none when null or empty) drawn over it by a throwaway ImGui context,
// read back from the window: what `--screenshot` writes.
std::vector<std::uint8_t> renderWithNote(const Renderer& renderer, int width, int height, const std::string& note,
                                         const Legend* legend = nullptr);

}  // namespace mapstation::gui
