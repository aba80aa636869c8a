// SPDX-License-Identifier: MIT
// OpenGL 3.3 core contexts for rendering with no window of our own: EGL surfaceless (Mesa; no X
// server needed) and a hidden GLFW window (the portable fallback). The renderer draws into
// framebuffers it creates, so neither context needs a default framebuffer.
#pragma once

#include "gics/core/support/error.h"

#include <memory>
#include <string>
#include <string_view>

namespace gics::render {

/// No GL context could be created, a shader failed to compile, or a GL limit was exceeded.
class RenderError : public Error {
 public:
  using Error::Error;
};

enum class ContextBackend {
  automatic,  ///< EGL surfaceless, else a hidden GLFW window
  egl,        ///< EGL surfaceless only (EGL_MESA_platform_surfaceless)
  glfw,       ///< a hidden GLFW window only (needs a display, e.g. xvfb-run)
};

/// Parses "auto", "egl" or "glfw"; throws InvalidArgument otherwise.
ContextBackend parse_context_backend(std::string_view name);

/// A current-able OpenGL 3.3 core context. Create, make current, draw; destroyed on this thread.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// Makes the context current on the calling thread.
  virtual void make_current() = 0;
  /// "egl-surfaceless" or "glfw-hidden-window".
  virtual std::string_view backend_name() const = 0;
  /// GL_RENDERER and GL_VERSION of the current context, e.g. "llvmpipe (...), 4.5 (Core Profile)".
  std::string renderer_description() const;
};

/// Creates a context and makes it current. Throws RenderError naming what failed (for
/// `automatic`, both attempts).
std::unique_ptr<GlContext> create_context(ContextBackend backend = ContextBackend::automatic);

namespace detail {
std::unique_ptr<GlContext> create_egl_context();   // egl_context.cpp
std::unique_ptr<GlContext> create_glfw_context();  // glfw_context.cpp
}  // namespace detail

}  // namespace gics::render
