// SPDX-License-Identifier: MIT
// Move-only owners of GL object names; deleted with the matching glDelete* call.
#pragma once

#include <epoxy/gl.h>

#include <utility>

namespace gics::render {

template <void (*Delete)(GLuint)>
class GlHandle {
 public:
  GlHandle() = default;
  explicit GlHandle(GLuint name) : name_(name) {}
  GlHandle(GlHandle&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
  GlHandle& operator=(GlHandle&& other) noexcept {
    if (this != &other) {
      reset();
      name_ = std::exchange(other.name_, 0);
    }
    return *this;
  }
  GlHandle(const GlHandle&) = delete;
  GlHandle& operator=(const GlHandle&) = delete;
  ~GlHandle() { reset(); }

  GLuint get() const { return name_; }
  explicit operator bool() const { return name_ != 0; }
  void reset() {
    if (name_ != 0) Delete(name_);
    name_ = 0;
  }

 private:
  GLuint name_ = 0;
};

namespace detail {
inline void delete_buffer(GLuint n) {
  glDeleteBuffers(1, &n);
}
inline void delete_vertex_array(GLuint n) {
  glDeleteVertexArrays(1, &n);
}
inline void delete_texture(GLuint n) {
  glDeleteTextures(1, &n);
}
inline void delete_framebuffer(GLuint n) {
  glDeleteFramebuffers(1, &n);
}
inline void delete_renderbuffer(GLuint n) {
  glDeleteRenderbuffers(1, &n);
}
inline void delete_program(GLuint n) {
  glDeleteProgram(n);
}
}  // namespace detail

using GlBuffer = GlHandle<detail::delete_buffer>;
using GlVertexArray = GlHandle<detail::delete_vertex_array>;
using GlTexture = GlHandle<detail::delete_texture>;
using GlFramebuffer = GlHandle<detail::delete_framebuffer>;
using GlRenderbuffer = GlHandle<detail::delete_renderbuffer>;
using GlProgramName = GlHandle<detail::delete_program>;

inline GlBuffer make_buffer() {
  GLuint n = 0;
  glGenBuffers(1, &n);
  return GlBuffer(n);
}
inline GlVertexArray make_vertex_array() {
  GLuint n = 0;
  glGenVertexArrays(1, &n);
  return GlVertexArray(n);
}
inline GlTexture make_texture() {
  GLuint n = 0;
  glGenTextures(1, &n);
  return GlTexture(n);
}
inline GlFramebuffer make_framebuffer() {
  GLuint n = 0;
  glGenFramebuffers(1, &n);
  return GlFramebuffer(n);
}
inline GlRenderbuffer make_renderbuffer() {
  GLuint n = 0;
  glGenRenderbuffers(1, &n);
  return GlRenderbuffer(n);
}

}  // namespace gics::render
