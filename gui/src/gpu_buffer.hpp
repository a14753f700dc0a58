#pragma once
// A vertex array with its one interleaved buffer, as the renderer caches them per layer key, and
// the one way vertices get into one: the data, its stride and the attributes read from it.
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "gl_functions.hpp"

namespace mapstation::gui {

struct GpuBuffer {
  GLuint vao = 0, vbo = 0;
  std::size_t count = 0;      // vertices
  std::uint64_t revision = 0;  // of the layer it holds
  bool used = false;           // drawn this frame (the others are freed after it)
};

// One attribute of an interleaved vertex: shader location, components, their type, and where it
// sits in the vertex. `integer`: read as integers (glVertexAttribIPointer, the pick ids).
struct VertexAttribute {
  GLuint location = 0;
  GLint components = 1;
  GLenum type = GL_FLOAT;
  std::size_t offset = 0;
  bool normalized = false;
  bool integer = false;
};

// Creates the buffer on first use, then replaces its data with `count` vertices of `stride` bytes.
void uploadVertices(GpuBuffer& buffer, const void* data, std::size_t count, std::size_t stride, GLenum usage,
                    std::initializer_list<VertexAttribute> attributes);

void release(GpuBuffer& buffer);

}  // namespace mapstation::gui
