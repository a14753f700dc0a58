// OSMesa is opened with dlopen rather than linked: the GUI executable also talks to the system
// libGL through GLFW, and having both GL implementations' symbols in one process invites clashes.
#include <GL/osmesa.h>
#include <dlfcn.h>

#include "mapstation/gui/gl_context.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define MAPSTATION_LEAK_CHECKED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAPSTATION_LEAK_CHECKED 1
#endif
#endif
#ifdef MAPSTATION_LEAK_CHECKED
#include <sanitizer/lsan_interface.h>
#endif

namespace mapstation::gui {
std::string loadGlFunctions(void* (*loader)(const char*));  // gl_functions.cpp

namespace {

struct OsMesaApi {
  void* library = nullptr;
  decltype(&OSMesaCreateContextAttribs) createContextAttribs = nullptr;
  decltype(&OSMesaMakeCurrent) makeCurrent = nullptr;
  decltype(&OSMesaDestroyContext) destroyContext = nullptr;
  decltype(&OSMesaGetProcAddress) getProcAddress = nullptr;
  std::string error;
};

const OsMesaApi& osMesa() {
  static const OsMesaApi api = [] {
    OsMesaApi a;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
      a.library = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (a.library) break;
    }
    if (!a.library) {
      a.error = "OSMesa (libOSMesa.so.8) is not installed; install libosmesa6 for offscreen rendering";
      return a;
    }
    a.createContextAttribs = reinterpret_cast<decltype(a.createContextAttribs)>(dlsym(a.library, "OSMesaCreateContextAttribs"));
    a.makeCurrent = reinterpret_cast<decltype(a.makeCurrent)>(dlsym(a.library, "OSMesaMakeCurrent"));
    a.destroyContext = reinterpret_cast<decltype(a.destroyContext)>(dlsym(a.library, "OSMesaDestroyContext"));
    a.getProcAddress = reinterpret_cast<decltype(a.getProcAddress)>(dlsym(a.library, "OSMesaGetProcAddress"));
    if (!a.createContextAttribs || !a.makeCurrent || !a.destroyContext || !a.getProcAddress) {
      a.error = "the OSMesa library lacks OSMesaCreateContextAttribs (needs Mesa >= 11)";
    }
#ifdef MAPSTATION_LEAK_CHECKED
    // Mesa's first OSMesaCreateContextAttribs in a process allocates state it never frees (a
    // 16-byte root at libOSMesa.so.8+0xb81de on Debian 12, in a function with no exported name,
    // which every later context's framebuffer from OSMesaMakeCurrent hangs off). A suppression can
    // only name that by the whole library, which would hide any leak through OSMesa, a context we
    // forget to destroy included. So under LeakSanitizer that state is allocated here, by a
    // throwaway context with leak checking off; every context MapStation creates is checked in
    // full (tests/reliability/sanitizers/lsan.supp has no OSMesa line; osmesa_leak_probe checks
    // that a forgotten context is still reported).
    if (a.error.empty()) {
      __lsan::ScopedDisabler mesa_process_state;
      const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_PROFILE, OSMESA_CORE_PROFILE, 0};
      if (OSMesaContext throwaway = a.createContextAttribs(attribs, nullptr)) a.destroyContext(throwaway);
    }
#endif
    return a;
  }();
  return api;
}

void* osMesaProc(const char* name) { return reinterpret_cast<void*>(osMesa().getProcAddress(name)); }

class OsMesaContext : public GlContext {
 public:
  OsMesaContext(int width, int height) : width_(width), height_(height) {
    const OsMesaApi& api = osMesa();
    if (!api.error.empty()) throw GlContextError(api.error);
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
      throw GlContextError("offscreen size " + std::to_string(width) + "x" + std::to_string(height) +
                           " is out of range (1..16384)");
    }
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context_ = api.createContextAttribs(attribs, nullptr);
    if (!context_) throw GlContextError("OSMesa could not create an OpenGL 3.3 core context");
    buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    makeCurrent();
    const std::string missing = loadGlFunctions(&osMesaProc);
    if (!missing.empty()) throw GlContextError("OSMesa lacks GL functions: " + missing);
  }
  ~OsMesaContext() override { osMesa().destroyContext(context_); }
  void makeCurrent() override {
    if (!osMesa().makeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw GlContextError("OSMesaMakeCurrent failed");
    }
  }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string description() const override {
    return "OSMesa " + std::to_string(width_) + "x" + std::to_string(height_) + ", " + currentGlDescription();
  }
  const std::vector<std::uint8_t>& buffer() const { return buffer_; }

 private:
  int width_, height_;
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> makeOsMesaContext(int width, int height) {
  return std::make_unique<OsMesaContext>(width, height);
}

std::vector<std::uint8_t> readOsMesaBuffer(GlContext& context) {
  auto* osmesa = dynamic_cast<OsMesaContext*>(&context);
  if (!osmesa) throw GlContextError("readOsMesaBuffer needs an OSMesa context");
  return osmesa->buffer();
}

}  // namespace mapstation::gui
