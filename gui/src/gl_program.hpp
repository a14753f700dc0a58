#pragma once
// A linked GLSL program built from two embedded shaders (shaders/, embedded at build time), with
// its uniform locations looked up once.
#include <string>
#include <unordered_map>

#include "gl_functions.hpp"

namespace mapstation::gui {

struct Program {
  GLuint id = 0;
  std::unordered_map<std::string, GLint> uniforms;

  // Throws std::runtime_error with the compiler's or linker's log.
  void build(const std::string& vert, const std::string& frag);
  GLint at(const char* name);
};

}  // namespace mapstation::gui
