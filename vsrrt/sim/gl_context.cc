#include "vsrrt/sim/gl_context.h"

#include <dlfcn.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <spdlog/spdlog.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr const char* kPackageHint =
    "install the Debian packages libegl-mesa0 libgl1-mesa-dri (EGL, preferred) or libosmesa6 (OSMesa), "
    "e.g. with scripts/install-deps.sh";

// Handles and entry points of whichever library this process uses (at most one).
struct GlState {
  void* library = nullptr;
  // EGL
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  PFNEGLMAKECURRENTPROC egl_make_current = nullptr;
  PFNEGLGETCURRENTCONTEXTPROC egl_get_current_context = nullptr;
  // OSMesa
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> osmesa_buffer;
  using OSMesaMakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using OSMesaGetCurrentContextFn = OSMesaContext (*)();
  OSMesaMakeCurrentFn osmesa_make_current = nullptr;
  OSMesaGetCurrentContextFn osmesa_get_current_context = nullptr;
};

constexpr int kOsmesaBufferSide = 16;  // The default framebuffer is unused: MuJoCo renders into its own FBO.

GlState& State() {
  static GlState state;
  return state;
}

std::string DescribeGl(void* (*get_proc)(const char*)) {
  using GetStringFn = const GLubyte* (*)(GLenum);
  auto get_string = reinterpret_cast<GetStringFn>(get_proc("glGetString"));
  if (!get_string) return "unknown";
  const GLubyte* renderer = get_string(GL_RENDERER);
  const GLubyte* version = get_string(GL_VERSION);
  return fmt::format("{} / {}", renderer ? reinterpret_cast<const char*>(renderer) : "?",
                     version ? reinterpret_cast<const char*>(version) : "?");
}

void* (*g_egl_get_proc)(const char*) = nullptr;
void* EglProc(const char* name) { return g_egl_get_proc ? g_egl_get_proc(name) : nullptr; }

void* OsmesaProc(const char* name) { return dlsym(State().library, name); }

// Tries EGL surfaceless; on failure returns the reason and leaves nothing loaded.
bool TryEgl(std::string* reason, std::string* description) {
  GlState& s = State();
  void* lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
  if (!lib) lib = dlopen("libEGL.so", RTLD_NOW | RTLD_GLOBAL);
  if (!lib) {
    *reason = fmt::format("cannot load libEGL.so.1 ({})", dlerror());
    return false;
  }
  auto fail = [&](const std::string& why) {
    *reason = why;
    dlclose(lib);
    return false;
  };
  auto get_proc = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(lib, "eglGetProcAddress"));
  if (!get_proc) return fail("libEGL has no eglGetProcAddress");
  auto sym = [&](const char* name) { return reinterpret_cast<void*>(get_proc(name)); };
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(sym("eglGetPlatformDisplayEXT"));
  auto initialize = reinterpret_cast<PFNEGLINITIALIZEPROC>(sym("eglInitialize"));
  auto terminate = reinterpret_cast<PFNEGLTERMINATEPROC>(sym("eglTerminate"));
  auto bind_api = reinterpret_cast<PFNEGLBINDAPIPROC>(sym("eglBindAPI"));
  auto choose_config = reinterpret_cast<PFNEGLCHOOSECONFIGPROC>(sym("eglChooseConfig"));
  auto create_context = reinterpret_cast<PFNEGLCREATECONTEXTPROC>(sym("eglCreateContext"));
  auto make_current = reinterpret_cast<PFNEGLMAKECURRENTPROC>(sym("eglMakeCurrent"));
  auto get_current = reinterpret_cast<PFNEGLGETCURRENTCONTEXTPROC>(sym("eglGetCurrentContext"));
  auto get_error = reinterpret_cast<PFNEGLGETERRORPROC>(sym("eglGetError"));
  if (!get_platform_display || !initialize || !terminate || !bind_api || !choose_config || !create_context ||
      !make_current || !get_current || !get_error) {
    return fail("libEGL lacks eglGetPlatformDisplayEXT or a core EGL entry point");
  }
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return fail("no EGL surfaceless (Mesa) display");
  EGLint major = 0, minor = 0;
  if (!initialize(display, &major, &minor)) {
    return fail(fmt::format("eglInitialize failed (EGL error 0x{:x}); is the Mesa driver (libgl1-mesa-dri) installed?",
                            get_error()));
  }
  auto fail_terminate = [&](const std::string& why) {
    terminate(display);
    return fail(why);
  };
  if (!bind_api(EGL_OPENGL_API)) return fail_terminate("eglBindAPI(EGL_OPENGL_API) failed");
  // Any config that can make a desktop-GL context (MuJoCo renders into its own framebuffer object);
  // with the no-config extension when the driver lists none.
  const EGLint with_pbuffer[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  const EGLint any_surface[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (!choose_config(display, with_pbuffer, &config, 1, &num_configs) || num_configs < 1) {
    if (!choose_config(display, any_surface, &config, 1, &num_configs) || num_configs < 1) config = nullptr;  // EGL_NO_CONFIG_KHR
  }
  EGLContext context = create_context(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    return fail_terminate(fmt::format("eglCreateContext failed (EGL error 0x{:x})", get_error()));
  }
  if (!make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    return fail_terminate(fmt::format("eglMakeCurrent without a surface failed (EGL error 0x{:x})", get_error()));
  }
  s.library = lib;
  s.display = display;
  s.context = context;
  s.egl_make_current = make_current;
  s.egl_get_current_context = get_current;
  g_egl_get_proc = reinterpret_cast<void* (*)(const char*)>(get_proc);
  *description = fmt::format("EGL {}.{} surfaceless: {}", major, minor, DescribeGl(&EglProc));
  return true;
}

// Tries OSMesa; on failure returns the reason and leaves nothing loaded.
bool TryOsmesa(std::string* reason, std::string* description) {
  GlState& s = State();
  void* lib = nullptr;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
    if ((lib = dlopen(name, RTLD_NOW | RTLD_GLOBAL))) break;
  }
  if (!lib) {
    *reason = fmt::format("cannot load libOSMesa.so.8 ({})", dlerror());
    return false;
  }
  using CreateFn = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
  auto create = reinterpret_cast<CreateFn>(dlsym(lib, "OSMesaCreateContextExt"));
  auto make_current = reinterpret_cast<GlState::OSMesaMakeCurrentFn>(dlsym(lib, "OSMesaMakeCurrent"));
  auto get_current = reinterpret_cast<GlState::OSMesaGetCurrentContextFn>(dlsym(lib, "OSMesaGetCurrentContext"));
  if (!create || !make_current || !get_current) {
    *reason = "libOSMesa lacks OSMesaCreateContextExt or OSMesaMakeCurrent";
    dlclose(lib);
    return false;
  }
  OSMesaContext context = create(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!context) {
    *reason = "OSMesaCreateContextExt failed";
    dlclose(lib);
    return false;
  }
  s.osmesa_buffer.assign(size_t(4) * kOsmesaBufferSide * kOsmesaBufferSide, 0);
  if (!make_current(context, s.osmesa_buffer.data(), GL_UNSIGNED_BYTE, kOsmesaBufferSide, kOsmesaBufferSide)) {
    *reason = "OSMesaMakeCurrent failed";
    dlclose(lib);
    return false;
  }
  s.library = lib;
  s.osmesa = context;
  s.osmesa_make_current = make_current;
  s.osmesa_get_current_context = get_current;
  *description = fmt::format("OSMesa: {}", DescribeGl(&OsmesaProc));
  return true;
}

}  // namespace

std::string to_string(GlBackend backend) { return backend == GlBackend::kEgl ? "egl" : "osmesa"; }

bool ParseGlBackendRequest(const std::string& request, GlBackend* backend) {
  if (request.empty() || request == "auto") return false;
  if (request == "egl") {
    *backend = GlBackend::kEgl;
    return true;
  }
  if (request == "osmesa") {
    *backend = GlBackend::kOsmesa;
    return true;
  }
  Throw("OpenGL backend '{}' (option gl_backend or environment variable VSRRT_GL) is not one of egl, osmesa, auto",
        request);
}

namespace {
std::mutex g_mutex;
std::unique_ptr<GlContext> g_instance;
}  // namespace

std::optional<GlBackend> GlContext::current_backend() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_instance) return std::nullopt;
  return g_instance->backend();
}

GlContext& GlContext::Acquire(const std::string& request) {
  std::string effective = request;
  if (effective.empty()) {
    const char* env = std::getenv("VSRRT_GL");
    if (env) effective = env;
  }
  GlBackend wanted = GlBackend::kEgl;
  const bool forced = ParseGlBackendRequest(effective, &wanted);

  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_instance) {
    if (forced && g_instance->backend_ != wanted) {
      Throw("OpenGL backend '{}' was requested, but this process already renders with '{}' (one backend per process)",
            to_string(wanted), to_string(g_instance->backend_));
    }
    return *g_instance;
  }

  std::string egl_reason = "not tried", osmesa_reason = "not tried", description;
  std::unique_ptr<GlContext> context(new GlContext());
  if ((!forced || wanted == GlBackend::kEgl) && TryEgl(&egl_reason, &description)) {
    context->backend_ = GlBackend::kEgl;
  } else if ((!forced || wanted == GlBackend::kOsmesa) && TryOsmesa(&osmesa_reason, &description)) {
    context->backend_ = GlBackend::kOsmesa;
  } else {
    Throw("no headless OpenGL for rendering (requested '{}'): EGL: {}; OSMesa: {}; {}",
          effective.empty() ? "auto" : effective, egl_reason, osmesa_reason, kPackageHint);
  }
  context->description_ = description;
  spdlog::debug("vsrrt sim: OpenGL context {}", description);
  g_instance = std::move(context);
  return *g_instance;
}

void GlContext::MakeCurrent() {
  GlState& s = State();
  if (backend_ == GlBackend::kEgl) {
    if (s.egl_get_current_context() == s.context) return;
    if (!s.egl_make_current(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context)) {
      Throw("eglMakeCurrent failed on this thread (is the context current on another thread?)");
    }
  } else {
    if (s.osmesa_get_current_context() == s.osmesa) return;
    if (!s.osmesa_make_current(s.osmesa, s.osmesa_buffer.data(), GL_UNSIGNED_BYTE, kOsmesaBufferSide,
                               kOsmesaBufferSide)) {
      Throw("OSMesaMakeCurrent failed on this thread");
    }
  }
}

}  // namespace vsrrt
