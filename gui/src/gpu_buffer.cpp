#include "gpu_buffer.hpp"

namespace mapstation::gui {

void uploadVertices(GpuBuffer& b, const void* data, std::size_t count, std::size_t stride, GLenum usage,
                    std::initializer_list<VertexAttribute> attributes) {
  if (!b.vao) {
    glGenVertexArrays(1, &b.vao);
    glGenBuffers(1, &b.vbo);
  }
  glBindVertexArray(b.vao);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(count * stride), data, usage);
  for (const VertexAttribute& a : attributes) {
    glEnableVertexAttribArray(a.location);
    const auto* offset = reinterpret_cast<const void*>(a.offset);
    const auto bytes = static_cast<GLsizei>(stride);
    if (a.integer) {
      glVertexAttribIPointer(a.location, a.components, a.type, bytes, offset);
    } else {
      glVertexAttribPointer(a.location, a.components, a.type, a.normalized ? GL_TRUE : GL_FALSE, bytes, offset);
    }
  }
  b.count = count;
}

void release(GpuBuffer& b) {
  if (b.vbo) glDeleteBuffers(1, &b.vbo);
  if (b.vao) glDeleteVertexArrays(1, &b.vao);
  b = {};
}

}  // namespace mapstation::gui
