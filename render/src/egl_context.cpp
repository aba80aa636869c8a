// SPDX-License-Identifier: MIT
// EGL surfaceless context (Mesa's EGL_MESA_platform_surfaceless): OpenGL with no X server and no
// window; everything renders into framebuffer objects.
#include "gics/render/context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstring>

namespace gics::render::detail {
namespace {

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  std::string out = "EGL surfaceless: ";
  out += what;
  out += " failed (error ";
  out += code;
  out += ')';
  return out;
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
      throw RenderError("EGL surfaceless: EGL_MESA_platform_surfaceless is not available");
    display_ =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw RenderError(egl_error("eglGetPlatformDisplay"));
    EGLint major = 0, minor = 0;
    if (eglInitialize(display_, &major, &minor) != EGL_TRUE)
      throw RenderError(egl_error("eglInitialize"));
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context") ||
        !has_extension(extensions, "EGL_KHR_no_config_context")) {
      eglTerminate(display_);
      throw RenderError("EGL surfaceless: the display lacks surfaceless or configless contexts");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      eglTerminate(display_);
      throw RenderError(egl_error("eglBindAPI(OpenGL)"));
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT) {
      const std::string message = egl_error("eglCreateContext(OpenGL 3.3 core)");
      eglTerminate(display_);
      throw RenderError(message);
    }
    make_current();
  }

  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

  void make_current() override {
    if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE)
      throw RenderError(egl_error("eglMakeCurrent"));
  }

  std::string_view backend_name() const override { return "egl-surfaceless"; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_context() {
  return std::make_unique<EglContext>();
}

}  // namespace gics::render::detail
