// SPDX-License-Identifier: MIT
// GLSL programs built from the embedded shader files, with `#include "file.glsl"` resolved and
// compile errors reported as file:line.
#pragma once

#include "gl_handles.h"

#include <glm/glm.hpp>

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace gics::render {

/// The text of an embedded shader with its includes expanded and `#line` directives inserted;
/// `files` receives the file name of each GLSL source-string number. Throws RenderError for a
/// missing file or an include cycle.
std::string expand_shader(std::string_view name, std::vector<std::string>& files);

/// Rewrites a driver's info log ("0:12(3): error: ...", "0(12) : error ...") to name the files.
std::string map_shader_log(const std::string& log, const std::vector<std::string>& files);

class GlProgram {
 public:
  /// Compiles and links the named embedded shaders (geometry may be empty). Throws RenderError.
  GlProgram(std::string_view vertex, std::string_view geometry, std::string_view fragment);

  void use() const { glUseProgram(name_.get()); }
  GLint uniform(const char* name);
  void set(const char* name, int value) { glUniform1i(uniform(name), value); }
  void set(const char* name, float value) { glUniform1f(uniform(name), value); }
  void set(const char* name, const glm::vec2& v) { glUniform2f(uniform(name), v.x, v.y); }
  void set(const char* name, const glm::vec3& v) { glUniform3f(uniform(name), v.x, v.y, v.z); }
  void set(const char* name, const glm::vec4& v) { glUniform4f(uniform(name), v.x, v.y, v.z, v.w); }
  void set(const char* name, const glm::mat4& m);
  void set(const char* name, const float* values, int count) {
    glUniform1fv(uniform(name), count, values);
  }

 private:
  GlProgramName name_;
  std::unordered_map<std::string, GLint> locations_;
};

}  // namespace gics::render
