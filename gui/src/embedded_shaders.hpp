#pragma once
// The GLSL sources of shaders/, compiled into the library (see gui/embed_shaders.cmake).
#include <string>
#include <vector>

namespace mapstation::gui {

struct EmbeddedShader {
  std::string name;  // file name, e.g. "points.vert"
  std::string source;
};

const std::vector<EmbeddedShader>& embeddedShaders();
// Throws std::logic_error when the build embedded no shader of that name.
const std::string& embeddedShader(const std::string& name);

}  // namespace mapstation::gui
