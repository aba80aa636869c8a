// SPDX-License-Identifier: MIT
#include "gics/render/context.h"

#include <epoxy/gl.h>

namespace gics::render {

ContextBackend parse_context_backend(std::string_view name) {
  if (name == "auto") return ContextBackend::automatic;
  if (name == "egl") return ContextBackend::egl;
  if (name == "glfw") return ContextBackend::glfw;
  throw InvalidArgument("unknown GL context '" + std::string(name) +
                        "' (expected auto, egl or glfw)");
}

std::string GlContext::renderer_description() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  std::string out = renderer != nullptr ? renderer : "unknown renderer";
  out += ", OpenGL ";
  out += version != nullptr ? version : "unknown";
  return out;
}

std::unique_ptr<GlContext> create_context(ContextBackend backend) {
  switch (backend) {
    case ContextBackend::egl:
      return detail::create_egl_context();
    case ContextBackend::glfw:
      return detail::create_glfw_context();
    case ContextBackend::automatic:
      break;
  }
  std::string egl_failure;
  try {
    return detail::create_egl_context();
  } catch (const RenderError& e) {
    egl_failure = e.what();
  }
  try {
    return detail::create_glfw_context();
  } catch (const RenderError& e) {
    std::string message = "no OpenGL 3.3 context: ";
    message += egl_failure;
    message += "; ";
    message += e.what();
    throw RenderError(message);
  }
}

}  // namespace gics::render
