#include "render/gl.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <GL/osmesa.h>

namespace formica::render {
namespace {

std::mutex g_env_mutex;  // guards setenv and context creation (OSMesa's first-use setup)
bool g_threads_chosen = false;

void ChooseThreads(int n) {
  // Mesa reads LP_NUM_THREADS when it makes its screen; the user's value wins.
  if (g_threads_chosen) return;
  g_threads_chosen = true;
  if (std::getenv("LP_NUM_THREADS") == nullptr) setenv("LP_NUM_THREADS", std::to_string(n).c_str(), 0);
}

// OSMesa's entry points, from the library opened at the first context (not linked:
// it brings llvmpipe, whose relocation cost every process about 70 ms at start-up).
// GL's own functions come through get_proc_address, as before.
struct OsMesaApi {
  decltype(&OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaGetCurrentContext) get_current_context = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
};

// Throws std::runtime_error saying why if the library or an entry point is missing
// (and tries again at the next call).
const OsMesaApi& OsMesa() {
  static const OsMesaApi api = [] {
    void* lib = dlopen(FORMICA_OSMESA_SONAME, RTLD_NOW | RTLD_LOCAL);  // never closed
    if (lib == nullptr) {
      const char* why = dlerror();
      throw std::runtime_error(std::string("cannot open OSMesa (" FORMICA_OSMESA_SONAME "): ") +
                               (why ? why : "unknown reason") + " (is libosmesa6 installed?)");
    }
    OsMesaApi a;
    auto load = [&](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
      if (fn == nullptr) throw std::runtime_error(std::string(FORMICA_OSMESA_SONAME " lacks ") + name);
    };
    load(a.create_context_attribs, "OSMesaCreateContextAttribs");
    load(a.destroy_context, "OSMesaDestroyContext");
    load(a.get_current_context, "OSMesaGetCurrentContext");
    load(a.get_proc_address, "OSMesaGetProcAddress");
    load(a.make_current, "OSMesaMakeCurrent");
    return a;
  }();
  return api;
}

}  // namespace

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 4 * 4);  // 4x4 RGBA: frames go to FBOs
};

void SetRasterThreads(int n) {
  std::lock_guard<std::mutex> lock(g_env_mutex);
  ChooseThreads(n < 0 ? 0 : n);
}

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  {
    std::lock_guard<std::mutex> lock(g_env_mutex);
    ChooseThreads(0);
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    impl_->ctx = OsMesa().create_context_attribs(attribs, nullptr);
  }
  if (impl_->ctx == nullptr) {
    throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core-profile context (is Mesa's llvmpipe installed?)");
  }
  MakeCurrent();
#define FORMICA_GL_LOAD(name)                                                               \
  gl_.name = reinterpret_cast<decltype(gl_.name)>(OsMesa().get_proc_address("gl" #name));    \
  if (gl_.name == nullptr) throw std::runtime_error("OSMesa context lacks gl" #name);
  FORMICA_GL_FUNCTIONS(FORMICA_GL_LOAD)
#undef FORMICA_GL_LOAD
  auto str = [&](GLenum e) {
    const GLubyte* s = gl_.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  description_ = "OpenGL " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

GlContext::~GlContext() {
  if (impl_ && impl_->ctx) OsMesa().destroy_context(impl_->ctx);
}

void GlContext::MakeCurrent() {
  if (!OsMesa().make_current(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

GlContext& ThreadContext() {
  // One per worker thread, reused by every evaluation on it; holds no run's data.
  thread_local std::unique_ptr<GlContext> context;
  if (!context) context = std::make_unique<GlContext>();
  else if (OsMesa().get_current_context() == nullptr) context->MakeCurrent();
  return *context;
}

bool OffscreenAvailable(std::string* why) {
  try {
    ThreadContext();
    return true;
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return false;
  }
}

void CheckGl(const GlFunctions& gl, const char* what) {
  const GLenum e = gl.GetError();
  if (e != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error 0x") + [&] {
    char b[16];
    std::snprintf(b, sizeof b, "%04x", e);
    return std::string(b);
  }() + " in " + what);
}

}  // namespace formica::render
