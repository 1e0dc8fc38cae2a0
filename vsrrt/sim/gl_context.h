#pragma once
// The process-wide headless OpenGL context MuJoCo renders with: EGL surfaceless (Mesa) or OSMesa.
// No GL/EGL type appears here; the libraries are opened at run time (dlopen) so that a machine
// without them gets a clear error instead of a program that does not start.

#include <optional>
#include <string>

namespace vsrrt {

/// A headless OpenGL implementation.
enum class GlBackend { kEgl, kOsmesa };

/// "egl" or "osmesa".
std::string to_string(GlBackend backend);

/// The process-wide OpenGL context. Only one backend per process: MuJoCo binds its GL function
/// pointers to the first GL library it finds loaded, so a second library would break it.
class GlContext {
 public:
  /// Returns the context, creating it on first use. `request` is "egl", "osmesa", "auto" or empty
  /// (empty: the environment variable VSRRT_GL, else auto = EGL first, then OSMesa).
  /// @throws vsrrt::Error when the request is not one of those names, when it names a backend other
  /// than the one this process already uses, or when no backend works (the message names the Debian
  /// packages to install: libegl-mesa0 libgl1-mesa-dri for EGL, libosmesa6 for OSMesa).
  static GlContext& Acquire(const std::string& request = "");

  /// The backend of the process-wide context, or nullopt when none was created yet.
  static std::optional<GlBackend> current_backend();

  /// Makes the context current on the calling thread. @throws vsrrt::Error when that fails.
  void MakeCurrent();

  GlBackend backend() const { return backend_; }
  /// GL_RENDERER and GL_VERSION strings, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Compatibility ...)".
  const std::string& description() const { return description_; }

  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

 private:
  GlContext() = default;
  GlBackend backend_ = GlBackend::kEgl;
  std::string description_;
};

/// Parses a backend request ("egl", "osmesa", "auto", "" = auto). Returns false for auto.
/// @throws vsrrt::Error naming the value and the accepted names when it is none of them.
bool ParseGlBackendRequest(const std::string& request, GlBackend* backend);

}  // namespace vsrrt
