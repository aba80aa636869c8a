// SPDX-License-Identifier: MIT
#include "gl_program.h"

#include "embedded_file.h"
#include "gics/render/context.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <regex>
#include <sstream>

namespace gics::render {
namespace {

void expand_into(std::string_view name, std::vector<std::string>& files,
                 std::vector<std::string>& stack, std::string& out) {
  const EmbeddedFile* file = find_embedded(kShaderFiles, kShaderFiles_count, name);
  if (file == nullptr) throw RenderError("shader file '" + std::string(name) + "' is not embedded");
  if (std::find(stack.begin(), stack.end(), name) != stack.end())
    throw RenderError("shader include cycle through '" + std::string(name) + "'");
  stack.emplace_back(name);
  const int source = static_cast<int>(files.size());
  files.emplace_back(name);
  // An included snippet has no #version: number its lines from its first.
  if (source > 0) out += "#line 1 " + std::to_string(source) + '\n';
  std::istringstream lines{std::string(file->text)};
  std::string line;
  int number = 0;
  static const std::regex include_re(R"re(^\s*#\s*include\s+"([^"]+)"\s*$)re");
  while (std::getline(lines, line)) {
    ++number;
    std::smatch match;
    if (std::regex_match(line, match, include_re)) {
      expand_into(match[1].str(), files, stack, out);
      out += "#line " + std::to_string(number + 1) + ' ' + std::to_string(source) + '\n';
      continue;
    }
    out += line;
    out += '\n';
    // Every file's first line is its own: after #version, number the lines of this file.
    if (number == 1 && line.rfind("#version", 0) == 0)
      out += "#line 2 " + std::to_string(source) + '\n';
  }
  stack.pop_back();
}

GLuint compile(GLenum type, std::string_view name) {
  std::vector<std::string> files;
  const std::string text = expand_shader(name, files);
  const GLuint shader = glCreateShader(type);
  const char* source = text.c_str();
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw RenderError("shader " + std::string(name) +
                      " failed to compile: " + map_shader_log(log, files));
  }
  return shader;
}

}  // namespace

std::string expand_shader(std::string_view name, std::vector<std::string>& files) {
  std::vector<std::string> stack;
  std::string out;
  expand_into(name, files, stack, out);
  return out;
}

std::string map_shader_log(const std::string& log, const std::vector<std::string>& files) {
  // Mesa: "0:12(3): error: ..."; NVIDIA: "0(12) : error ...".
  static const std::regex mesa_re(R"((\d+):(\d+)\((\d+)\))");
  static const std::regex nvidia_re(R"((\d+)\((\d+)\) :)");
  auto file_of = [&](const std::string& index) {
    const std::size_t i = std::stoul(index);
    return i < files.size() ? files[i] : "source " + index;
  };
  std::string out;
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.find_first_not_of(" \t\r\n\0", 0, 5) == std::string::npos) continue;
    std::smatch match;
    if (std::regex_search(line, match, mesa_re))
      line = match.prefix().str() + file_of(match[1]) + ":" + match[2].str() + ":" +
             match[3].str() + match.suffix().str();
    else if (std::regex_search(line, match, nvidia_re))
      line = match.prefix().str() + file_of(match[1]) + ":" + match[2].str() + ":" +
             match.suffix().str();
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

GlProgram::GlProgram(std::string_view vertex, std::string_view geometry,
                     std::string_view fragment) {
  const GLuint program = glCreateProgram();
  name_ = GlProgramName(program);
  std::vector<GLuint> shaders;
  auto attach = [&](GLenum type, std::string_view file) {
    if (file.empty()) return;
    shaders.push_back(compile(type, file));
    glAttachShader(program, shaders.back());
  };
  try {
    attach(GL_VERTEX_SHADER, vertex);
    attach(GL_GEOMETRY_SHADER, geometry);
    attach(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    for (GLuint s : shaders) glDeleteShader(s);
    throw;
  }
  glLinkProgram(program);
  for (GLuint s : shaders) glDeleteShader(s);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    throw RenderError("program " + std::string(vertex) + "+" + std::string(fragment) +
                      " failed to link: " + log);
  }
}

GLint GlProgram::uniform(const char* name) {
  auto it = locations_.find(name);
  if (it == locations_.end())
    it = locations_.emplace(name, glGetUniformLocation(name_.get(), name)).first;
  return it->second;
}

void GlProgram::set(const char* name, const glm::mat4& m) {
  glUniformMatrix4fv(uniform(name), 1, GL_FALSE, glm::value_ptr(m));
}

}  // namespace gics::render
