#include "mapstation/gui/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "gl_functions.hpp"
#include "gl_program.hpp"
#include "gpu_buffer.hpp"
#include "render_signature.hpp"

namespace mapstation::gui {

struct Renderer::Impl {
  Program points, lines, grid;
  GLuint fbo = 0, color_tex = 0, id_rb = 0, depth_rb = 0;
  int width = 0, height = 0;
  // Render on demand: the last drawn frame's signature and stats (valid while has_last).
  bool has_last = false;
  std::uint64_t last_signature = 0;  // without the budget
  std::size_t last_budget = 0;
  double last_keep = 0.0;  // the fraction of every layer drawn
  FrameStats last_stats;
  std::uint64_t renders = 0;
  std::unordered_map<std::uint64_t, GpuBuffer> point_buffers, line_buffers;
  GpuBuffer grid_quad;
  GLuint grid_tex = 0;
  // What the grid texture and quad were made from. The revision is the key of the cells (the
  // producers move it whenever a cell changes: the session scene per grid revision and view, the
  // grid editor per stroke step), so no cell is compared; the placement differs per view (the
  // quad's height) under one revision and is compared too.
  std::uint64_t grid_revision = ~0ull;
  int tex_width = 0, tex_height = 0;       // the texture's storage
  std::array<double, 7> grid_placement{};  // width, height, resolution, origin x/y/yaw, z

  static std::array<double, 7> placementOf(const GridLayer& g) {
    return {static_cast<double>(g.width), static_cast<double>(g.height), g.resolution, g.origin_x, g.origin_y, g.origin_yaw, g.z};
  }
  bool cellsChanged(const GridLayer& g) const { return !grid_tex || grid_revision != g.revision || tex_width != g.width || tex_height != g.height; }
  bool placementChanged(const GridLayer& g) const { return !grid_quad.vao || grid_placement != placementOf(g); }
  void releaseCaches();

  void resize(int w, int h) {
    if (w == width && h == height && fbo) return;
    if (fbo) {
      glDeleteFramebuffers(1, &fbo);
      glDeleteTextures(1, &color_tex);
      glDeleteRenderbuffers(1, &id_rb);
      glDeleteRenderbuffers(1, &depth_rb);
    }
    width = w;
    height = h;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenTextures(1, &color_tex);
    glBindTexture(GL_TEXTURE_2D, color_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_tex, 0);
    glGenRenderbuffers(1, &id_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, id_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32I, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, id_rb);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("the render framebuffer is incomplete (status " + std::to_string(status) + ")");
    }
  }

  // Points: x, y, z and the value the colouring reads (height, intensity, ...) as the 4th float.
  void uploadPoints(GpuBuffer& b, const DisplayPoints& pts) {
    uploadVertices(b, pts.data(), pts.size(), sizeof(Eigen::Vector4f), GL_STATIC_DRAW,
                   {{0, 3, GL_FLOAT, 0}, {1, 1, GL_FLOAT, 3 * sizeof(float)}});
  }

  void uploadLines(GpuBuffer& b, const std::vector<LineVertex>& v) {
    uploadVertices(b, v.data(), v.size(), sizeof(LineVertex), GL_DYNAMIC_DRAW,
                   {{0, 3, GL_FLOAT, offsetof(LineVertex, position)},
                    {1, 4, GL_UNSIGNED_BYTE, offsetof(LineVertex, color), /*normalized=*/true},
                    {2, 1, GL_INT, offsetof(LineVertex, pick_id), false, /*integer=*/true}});
  }

  // The cells into the texture (the whole grid: the layer says which revision, not which cells).
  void uploadCells(const GridLayer& g) {
    if (!grid_tex) glGenTextures(1, &grid_tex);
    glBindTexture(GL_TEXTURE_2D, grid_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, g.width, g.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, g.cells.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    grid_revision = g.revision;
    tex_width = g.width;
    tex_height = g.height;
  }

  // Pick display (#18): the on-top point layers' colour, whole and without depth test, after
  // the others (also on a refinement frame: its new points would cover them). Their pick ids
  // were drawn in the others' pass as without the highlight (budget, depth), so a highlighted
  // scan does not hide the scans under it from the next pick.
  void drawOnTopPoints(const Scene& scene, FrameStats& stats) {
    const GLenum color_only[] = {GL_COLOR_ATTACHMENT0};
    glDrawBuffers(1, color_only);
    glDisable(GL_DEPTH_TEST);
    for (const auto& layer : scene.points) {
      if (!layer.on_top || !layer.points || layer.points->empty()) continue;
      GpuBuffer& b = point_buffers[layer.key];
      if (!b.vao || b.revision != layer.revision || b.count != layer.points->size()) {
        uploadPoints(b, *layer.points);
        b.revision = layer.revision;
        ++stats.layers_uploaded;
      }
      b.used = true;
      glUniform1i(points.at("u_coloring"), layer.override_color ? 2 : static_cast<int>(scene.coloring));
      const Eigen::Vector4f c = toFloatColor(layer.color);
      glUniform4f(points.at("u_color"), c.x(), c.y(), c.z(), c.w());
      glUniform1f(points.at("u_value"), layer.value);
      glUniform1f(points.at("u_point_size"), layer.point_size);
      glUniform1i(points.at("u_pick_id"), layer.pick_id);
      glUniformMatrix4fv(points.at("u_model"), 1, GL_FALSE, layer.model.data());
      glBindVertexArray(b.vao);
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(b.count));
      stats.points_drawn += b.count;
      stats.points_on_top += b.count;
    }
    glEnable(GL_DEPTH_TEST);
  }

  void placeGrid(const GridLayer& g) {
    // The quad: the cells' corners rotated by origin_yaw about the origin (map_server's pose).
    const float c = static_cast<float>(std::cos(g.origin_yaw)), s = static_cast<float>(std::sin(g.origin_yaw));
    const float w = static_cast<float>(g.width * g.resolution), h = static_cast<float>(g.height * g.resolution);
    auto corner = [&](float u, float v) {
      const float x = u * w, y = v * h;
      return std::array<float, 5>{static_cast<float>(g.origin_x) + c * x - s * y,
                                  static_cast<float>(g.origin_y) + s * x + c * y, static_cast<float>(g.z), u, v};
    };
    const std::array<std::array<float, 5>, 6> quad = {corner(0, 0), corner(1, 0), corner(1, 1),
                                                       corner(0, 0), corner(1, 1), corner(0, 1)};
    // Position, then the texture coordinate.
    uploadVertices(grid_quad, quad.data(), quad.size(), sizeof(quad[0]), GL_STATIC_DRAW,
                   {{0, 3, GL_FLOAT, 0}, {1, 2, GL_FLOAT, 3 * sizeof(float)}});
    grid_placement = placementOf(g);
  }
};

void Renderer::Impl::releaseCaches() {
  has_last = false;
  for (auto& [key, b] : point_buffers) release(b);
  for (auto& [key, b] : line_buffers) release(b);
  point_buffers.clear();
  line_buffers.clear();
  release(grid_quad);
  if (grid_tex) glDeleteTextures(1, &grid_tex);
  grid_tex = 0;
  grid_revision = ~0ull;
  tex_width = tex_height = 0;
  grid_placement = {};
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  impl_->points.build("points.vert", "points.frag");
  impl_->lines.build("lines.vert", "lines.frag");
  impl_->grid.build("grid.vert", "grid.frag");
}

Renderer::~Renderer() {
  for (auto& [key, b] : impl_->point_buffers) release(b);
  for (auto& [key, b] : impl_->line_buffers) release(b);
  release(impl_->grid_quad);
  if (impl_->grid_tex) glDeleteTextures(1, &impl_->grid_tex);
  if (impl_->fbo) {
    glDeleteFramebuffers(1, &impl_->fbo);
    glDeleteTextures(1, &impl_->color_tex);
    glDeleteRenderbuffers(1, &impl_->id_rb);
    glDeleteRenderbuffers(1, &impl_->depth_rb);
  }
  glDeleteProgram(impl_->points.id);
  glDeleteProgram(impl_->lines.id);
  glDeleteProgram(impl_->grid.id);
}

FrameStats Renderer::render(const Scene& scene, const OrbitCamera& camera, int width, int height) {
  return render(scene, camera, width, height, RenderOptions{});
}

FrameStats Renderer::render(const Scene& scene, const OrbitCamera& camera, int width, int height, const RenderOptions& options) {
  Impl& d = *impl_;
  FrameStats stats;
  const int w = std::max(1, width), h = std::max(1, height);
  std::size_t budget = scene.point_budget;
  if (options.max_points > 0 && (budget == 0 || options.max_points < budget)) budget = options.max_points;
  const std::uint64_t signature = signatureOf(scene, camera.viewProjection(w, h), w, h, options.write_pick_ids);
  const std::size_t total = scene.totalPoints();
  // Pick display (#18): on-top layers are drawn whole; the budget thins the rest.
  std::size_t on_top_points = 0;
  for (const auto& layer : scene.points) on_top_points += layer.on_top && layer.points ? layer.points->size() : 0;
  const std::size_t thinned = total - on_top_points;
  double keep = (budget > 0 && thinned > budget) ? static_cast<double>(budget) / static_cast<double>(thinned) : 1.0;
  const bool same_base = d.has_last && d.fbo && d.width == w && d.height == h && signature == d.last_signature;
  if (options.reuse_unchanged && same_base && keep == d.last_keep) {
    stats = d.last_stats;
    stats.layers_uploaded = 0;
    stats.grid_uploaded = false;
    stats.refined = false;
    stats.reused = true;
    return stats;
  }
  // A refinement: the same picture with more of every layer's points, drawn on top of the last
  // frame (no clear, no grid, no depth-tested lines), then the on-top lines again over them.
  bool refine = false;
  if (options.refine_step > 0 && same_base && keep > d.last_keep && thinned > 0) {
    const double points = d.last_keep * static_cast<double>(thinned) + static_cast<double>(options.refine_step);
    if (points < keep * static_cast<double>(thinned)) {  // else the step reaches the budget: exactly it
      keep = points / static_cast<double>(thinned);
      budget = static_cast<std::size_t>(points);
    }
    refine = true;
  }
  ++d.renders;
  stats.budget = budget;
  stats.refined = refine;
  d.resize(w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, d.fbo);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(options.write_pick_ids ? 2 : 1, buffers);
  glViewport(0, 0, d.width, d.height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glEnable(GL_PROGRAM_POINT_SIZE);
  if (!refine) {
    const Eigen::Vector4f bg = toFloatColor(scene.background);
    glClearBufferfv(GL_COLOR, 0, bg.data());
    const GLint no_id[4] = {0, 0, 0, 0};
    if (options.write_pick_ids) glClearBufferiv(GL_COLOR, 1, no_id);
    const float one = 1.f;
    glClearBufferfv(GL_DEPTH, 0, &one);
  }
  const Eigen::Matrix4f vp = camera.viewProjection(d.width, d.height);

  for (auto& [key, b] : d.point_buffers) b.used = false;
  for (auto& [key, b] : d.line_buffers) b.used = false;

  // Grid first: the points stand on it.
  // (A layer whose cells do not fill width x height is not drawn: the upload would read past them.)
  if (!refine && scene.grid && scene.grid->width > 0 && scene.grid->height > 0 &&
      scene.grid->cells.size() == static_cast<std::size_t>(scene.grid->width) * static_cast<std::size_t>(scene.grid->height)) {
    if (d.cellsChanged(*scene.grid)) {
      d.uploadCells(*scene.grid);
      ++stats.layers_uploaded;
      stats.grid_uploaded = true;
    }
    if (d.placementChanged(*scene.grid)) d.placeGrid(*scene.grid);
    glUseProgram(d.grid.id);
    glUniformMatrix4fv(d.grid.at("u_view_projection"), 1, GL_FALSE, vp.data());
    glUniform1i(d.grid.at("u_pick_id"), scene.grid->pick_id);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, d.grid_tex);
    glUniform1i(d.grid.at("u_cells"), 0);
    glBindVertexArray(d.grid_quad.vao);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }

  // Points, thinned to the budget: every layer draws the same fraction of its (shuffled) points.
  stats.points_total = total;
  glUseProgram(d.points.id);
  glUniformMatrix4fv(d.points.at("u_view_projection"), 1, GL_FALSE, vp.data());
  const Eigen::Vector2f* range = &scene.height_range;
  if (scene.coloring == PointColoring::Intensity) range = &scene.intensity_range;
  if (scene.coloring == PointColoring::Correction) range = &scene.value_range;
  glUniform2f(d.points.at("u_range"), range->x(), range->y());
  glUniform1f(d.points.at("u_clip_above"), scene.clip_above);
  for (const auto& layer : scene.points) {
    if (!layer.points || layer.points->empty() || (layer.on_top && !options.write_pick_ids)) continue;
    GpuBuffer& b = d.point_buffers[layer.key];
    if (!b.vao || b.revision != layer.revision || b.count != layer.points->size()) {
      d.uploadPoints(b, *layer.points);
      b.revision = layer.revision;
      ++stats.layers_uploaded;
    }
    b.used = true;
    const auto n = static_cast<std::size_t>(std::ceil(keep * static_cast<double>(b.count)));
    const int mode = layer.override_color ? 2 : static_cast<int>(scene.coloring);
    glUniform1i(d.points.at("u_coloring"), mode);
    const Eigen::Vector4f c = toFloatColor(layer.color);
    glUniform4f(d.points.at("u_color"), c.x(), c.y(), c.z(), c.w());
    glUniform1f(d.points.at("u_value"), layer.value);
    glUniform1f(d.points.at("u_point_size"), layer.point_size);
    glUniform1i(d.points.at("u_pick_id"), layer.pick_id);
    glUniformMatrix4fv(d.points.at("u_model"), 1, GL_FALSE, layer.model.data());
    glBindVertexArray(b.vao);
    const std::size_t first = refine ? std::min(b.count, static_cast<std::size_t>(std::ceil(d.last_keep * static_cast<double>(b.count)))) : 0;
    const std::size_t last = std::min(n, b.count);
    // Pick display (#18): an on-top layer's ids only here (its colour comes whole, at the end).
    const GLenum id_only[] = {GL_NONE, GL_COLOR_ATTACHMENT1};
    if (layer.on_top) glDrawBuffers(2, id_only);
    if (last > first) glDrawArrays(GL_POINTS, static_cast<GLint>(first), static_cast<GLsizei>(last - first));
    if (layer.on_top) {
      glDrawBuffers(2, buffers);
      continue;
    }
    stats.points_drawn += std::min(n, b.count);
  }
  d.drawOnTopPoints(scene, stats);
  glDrawBuffers(options.write_pick_ids ? 2 : 1, buffers);

  // Lines and markers; the "on top" layers last, without depth test.
  glUseProgram(d.lines.id);
  glUniformMatrix4fv(d.lines.at("u_view_projection"), 1, GL_FALSE, vp.data());
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) glDisable(GL_DEPTH_TEST);
    for (const auto& layer : scene.lines) {
      if (layer.on_top != (pass == 1) || layer.vertices.empty()) continue;
      GpuBuffer& b = d.line_buffers[layer.key];
      if (!b.vao || b.revision != layer.revision || b.count != layer.vertices.size()) {
        d.uploadLines(b, layer.vertices);
        b.revision = layer.revision;
        ++stats.layers_uploaded;
      }
      b.used = true;
      if (refine && pass == 0) continue;  // under the new points already
      glUniform1f(d.lines.at("u_point_size"), layer.width);
      glLineWidth(layer.width);
      glBindVertexArray(b.vao);
      const GLenum mode = layer.primitive == Primitive::Lines       ? GL_LINES
                          : layer.primitive == Primitive::LineStrip ? GL_LINE_STRIP
                                                                    : GL_POINTS;
      glDrawArrays(mode, 0, static_cast<GLsizei>(b.count));
    }
  }
  glEnable(GL_DEPTH_TEST);
  glLineWidth(1.f);
  glBindVertexArray(0);

  // Buffers of layers that left the scene are freed, so closing a session frees its GPU memory.
  for (auto* cache : {&d.point_buffers, &d.line_buffers}) {
    for (auto it = cache->begin(); it != cache->end();) {
      if (!it->second.used) {
        release(it->second);
        it = cache->erase(it);
      } else {
        ++it;
      }
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  // Reuse is only safe when this frame wrote the pick ids too (a pick on a kept frame reads them).
  d.has_last = options.write_pick_ids;
  d.last_signature = signature;
  d.last_budget = budget;
  d.last_keep = keep;
  d.last_stats = stats;
  return stats;
}

void MovingBudget::update(std::size_t points_drawn, double render_ms, double target_ms, std::size_t full) {
  if (points_drawn == 0 || (render_ms <= target_ms && cap_ == 0)) return;
  const double ratio = std::clamp(target_ms / std::max(render_ms, 0.1), 0.5, 1.25);
  const double next = std::max(static_cast<double>(kMinPoints), static_cast<double>(points_drawn) * ratio);
  cap_ = next >= static_cast<double>(full) ? 0 : static_cast<std::size_t>(next);
}

std::uint64_t Renderer::renders() const { return impl_->renders; }

void Renderer::invalidate() { impl_->has_last = false; }

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }

std::vector<std::uint8_t> Renderer::readColor() const {
  const Impl& d = *impl_;
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(d.width) * d.height * 4);
  if (!d.fbo) return rows;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, d.width, d.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  // GL's rows go bottom-up; images go top-down.
  std::vector<std::uint8_t> image(rows.size());
  const std::size_t stride = static_cast<std::size_t>(d.width) * 4;
  for (int y = 0; y < d.height; ++y) {
    std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>((d.height - 1 - y) * stride), stride,
                image.begin() + static_cast<std::ptrdiff_t>(y * stride));
  }
  return image;
}

Pick Renderer::pick(int x, int y) const {
  const Impl& d = *impl_;
  if (!d.fbo || x < 0 || y < 0 || x >= d.width || y >= d.height) return {};
  GLint code = 0;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(x, d.height - 1 - y, 1, 1, GL_RED_INTEGER, GL_INT, &code);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  return decodePick(code);
}

Pick Renderer::pickNear(int x, int y, int radius) const {
  const Impl& d = *impl_;
  if (!d.fbo) return {};
  const int x0 = std::max(0, x - radius), x1 = std::min(d.width - 1, x + radius);
  const int y0 = std::max(0, y - radius), y1 = std::min(d.height - 1, y + radius);
  if (x0 > x1 || y0 > y1) return {};
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<GLint> codes(static_cast<std::size_t>(w) * h, 0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(x0, d.height - 1 - y1, w, h, GL_RED_INTEGER, GL_INT, codes.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  Pick best;
  int best_d2 = radius * radius + 1;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const GLint code = codes[static_cast<std::size_t>(row) * w + col];
      if (code <= 0) continue;
      const int px = x0 + col, py = y1 - row;  // rows come bottom-up
      const int d2 = (px - x) * (px - x) + (py - y) * (py - y);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = decodePick(code);
      }
    }
  }
  return best;
}

void Renderer::blitToDefaultFramebuffer(int width, int height) const {
  const Impl& d = *impl_;
  if (!d.fbo) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, d.width, d.height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

unsigned Renderer::colorTexture() const { return impl_->color_tex; }

void Renderer::clearCaches() { impl_->releaseCaches(); }

std::size_t Renderer::cachedLayers() const { return impl_->point_buffers.size() + impl_->line_buffers.size(); }

}  // namespace mapstation::gui
