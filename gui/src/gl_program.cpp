#include "gl_program.hpp"

#include <stdexcept>

#include "embedded_shaders.hpp"

namespace mapstation::gui {

const std::string& embeddedShader(const std::string& name) {
  for (const auto& s : embeddedShaders()) {
    if (s.name == name) return s.source;
  }
  throw std::logic_error("shader " + name + " was not embedded at build time");
}

namespace {

GLuint compileShader(GLenum type, const std::string& name) {
  const std::string& source = embeddedShader(name);
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error("shader " + name + " does not compile: " + log);
  }
  return shader;
}

}  // namespace

void Program::build(const std::string& vert, const std::string& frag) {
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vert);
  const GLuint fs = compileShader(GL_FRAGMENT_SHADER, frag);
  id = glCreateProgram();
  glAttachShader(id, vs);
  glAttachShader(id, fs);
  glLinkProgram(id);
  glDetachShader(id, vs);
  glDetachShader(id, fs);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(id, sizeof(log), nullptr, log);
    throw std::runtime_error("shaders " + vert + " + " + frag + " do not link: " + log);
  }
}

GLint Program::at(const char* name) {
  auto it = uniforms.find(name);
  if (it == uniforms.end()) it = uniforms.emplace(name, glGetUniformLocation(id, name)).first;
  return it->second;
}

}  // namespace mapstation::gui
