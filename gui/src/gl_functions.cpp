#include "gl_functions.hpp"

#include "mapstation/gui/gl_context.hpp"

#define MAPSTATION_GL_DEFINE(type, name) type mapstation_##name = nullptr;
MAPSTATION_GL_FUNCTIONS(MAPSTATION_GL_DEFINE)
#undef MAPSTATION_GL_DEFINE

namespace mapstation::gui {

std::string loadGlFunctions(GlProcLoader loader) {
  std::string missing;
#define MAPSTATION_GL_LOAD(type, name)                                   \
  mapstation_##name = reinterpret_cast<type>(loader(#name));             \
  if (!mapstation_##name) missing += (missing.empty() ? "" : ", ") + std::string(#name);
  MAPSTATION_GL_FUNCTIONS(MAPSTATION_GL_LOAD)
#undef MAPSTATION_GL_LOAD
  return missing;
}

std::string currentGlDescription() {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", GL " + (version ? version : "?");
}

}  // namespace mapstation::gui
