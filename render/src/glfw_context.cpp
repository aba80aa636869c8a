// SPDX-License-Identifier: MIT
// A hidden GLFW window as the context provider where EGL surfaceless is missing (needs a
// display: X11, Wayland, or xvfb-run). The only file of render/ that includes GLFW.
#include "gics/render/context.h"

#include <epoxy/gl.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <mutex>

namespace gics::render::detail {
namespace {

std::mutex glfw_mutex;
int glfw_users = 0;
std::string glfw_last_error;

void on_glfw_error(int /*code*/, const char* description) {
  glfw_last_error = description;
}

class GlfwContext final : public GlContext {
 public:
  GlfwContext() {
    std::lock_guard lock(glfw_mutex);
    glfwSetErrorCallback(on_glfw_error);
    if (glfw_users == 0 && glfwInit() != GLFW_TRUE)
      throw RenderError("GLFW hidden window: glfwInit failed (" + glfw_last_error + ")");
    ++glfw_users;
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(64, 64, "gics offscreen", nullptr, nullptr);
    if (window_ == nullptr) {
      if (--glfw_users == 0) glfwTerminate();
      throw RenderError("GLFW hidden window: no OpenGL 3.3 core window (" + glfw_last_error + ")");
    }
    glfwMakeContextCurrent(window_);
  }

  ~GlfwContext() override {
    std::lock_guard lock(glfw_mutex);
    glfwDestroyWindow(window_);
    if (--glfw_users == 0) glfwTerminate();
  }

  void make_current() override { glfwMakeContextCurrent(window_); }
  std::string_view backend_name() const override { return "glfw-hidden-window"; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> create_glfw_context() {
  return std::make_unique<GlfwContext>();
}

}  // namespace gics::render::detail
