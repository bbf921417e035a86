#include "gl_api.hpp"

#include <bit>
#include <cstring>

namespace curtain::render {
namespace {

// Loads one entry point. std::bit_cast converts the loader's void* to the function
// pointer type without the object-to-function cast that ISO C++ leaves undefined.
template <class Function>
bool load_one(GlProcLoader load, Function& slot, const char* name, std::string& error) {
  static_assert(sizeof(Function) == sizeof(void*));
  slot = std::bit_cast<Function>(load(name));
  if (slot == nullptr && error.empty()) error = std::string("OpenGL function ") + name + " is missing";
  return slot != nullptr;
}

}  // namespace

bool has_gl_extension(const GlApi& gl, const char* extension) {
  GLint count = 0;
  gl.GetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const auto* name = reinterpret_cast<const char*>(gl.GetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (name != nullptr && std::strcmp(name, extension) == 0) return true;
  }
  return false;
}

bool load_gl_api(GlProcLoader load, GlApi& gl, std::string& error) {
  error.clear();
  bool ok = true;
  ok &= load_one(load, gl.GetError, "glGetError", error);
  ok &= load_one(load, gl.GetIntegerv, "glGetIntegerv", error);
  ok &= load_one(load, gl.GetFloatv, "glGetFloatv", error);
  ok &= load_one(load, gl.GetString, "glGetString", error);
  ok &= load_one(load, gl.GetStringi, "glGetStringi", error);
  ok &= load_one(load, gl.Enable, "glEnable", error);
  ok &= load_one(load, gl.Disable, "glDisable", error);
  ok &= load_one(load, gl.Viewport, "glViewport", error);
  ok &= load_one(load, gl.Scissor, "glScissor", error);
  ok &= load_one(load, gl.ClearColor, "glClearColor", error);
  ok &= load_one(load, gl.Clear, "glClear", error);
  ok &= load_one(load, gl.LineWidth, "glLineWidth", error);
  ok &= load_one(load, gl.DrawArrays, "glDrawArrays", error);
  ok &= load_one(load, gl.BindFramebuffer, "glBindFramebuffer", error);
  ok &= load_one(load, gl.GenFramebuffers, "glGenFramebuffers", error);
  ok &= load_one(load, gl.DeleteFramebuffers, "glDeleteFramebuffers", error);
  ok &= load_one(load, gl.FramebufferTexture2D, "glFramebufferTexture2D", error);
  ok &= load_one(load, gl.CheckFramebufferStatus, "glCheckFramebufferStatus", error);
  ok &= load_one(load, gl.Uniform4fv, "glUniform4fv", error);
  ok &= load_one(load, gl.ReadBuffer, "glReadBuffer", error);
  ok &= load_one(load, gl.PixelStorei, "glPixelStorei", error);
  ok &= load_one(load, gl.ReadPixels, "glReadPixels", error);
  ok &= load_one(load, gl.GenVertexArrays, "glGenVertexArrays", error);
  ok &= load_one(load, gl.DeleteVertexArrays, "glDeleteVertexArrays", error);
  ok &= load_one(load, gl.BindVertexArray, "glBindVertexArray", error);
  ok &= load_one(load, gl.GenBuffers, "glGenBuffers", error);
  ok &= load_one(load, gl.DeleteBuffers, "glDeleteBuffers", error);
  ok &= load_one(load, gl.BindBuffer, "glBindBuffer", error);
  ok &= load_one(load, gl.BufferData, "glBufferData", error);
  ok &= load_one(load, gl.BufferSubData, "glBufferSubData", error);
  ok &= load_one(load, gl.VertexAttribPointer, "glVertexAttribPointer", error);
  ok &= load_one(load, gl.EnableVertexAttribArray, "glEnableVertexAttribArray", error);
  ok &= load_one(load, gl.CreateShader, "glCreateShader", error);
  ok &= load_one(load, gl.DeleteShader, "glDeleteShader", error);
  ok &= load_one(load, gl.ShaderSource, "glShaderSource", error);
  ok &= load_one(load, gl.CompileShader, "glCompileShader", error);
  ok &= load_one(load, gl.GetShaderiv, "glGetShaderiv", error);
  ok &= load_one(load, gl.GetShaderInfoLog, "glGetShaderInfoLog", error);
  ok &= load_one(load, gl.CreateProgram, "glCreateProgram", error);
  ok &= load_one(load, gl.DeleteProgram, "glDeleteProgram", error);
  ok &= load_one(load, gl.AttachShader, "glAttachShader", error);
  ok &= load_one(load, gl.BindAttribLocation, "glBindAttribLocation", error);
  ok &= load_one(load, gl.LinkProgram, "glLinkProgram", error);
  ok &= load_one(load, gl.GetProgramiv, "glGetProgramiv", error);
  ok &= load_one(load, gl.GetProgramInfoLog, "glGetProgramInfoLog", error);
  ok &= load_one(load, gl.UseProgram, "glUseProgram", error);
  ok &= load_one(load, gl.GetUniformLocation, "glGetUniformLocation", error);
  ok &= load_one(load, gl.Uniform2f, "glUniform2f", error);
  ok &= load_one(load, gl.Uniform4f, "glUniform4f", error);
  ok &= load_one(load, gl.Uniform3f, "glUniform3f", error);
  ok &= load_one(load, gl.Uniform1i, "glUniform1i", error);
  ok &= load_one(load, gl.Uniform1f, "glUniform1f", error);
  ok &= load_one(load, gl.GenTextures, "glGenTextures", error);
  ok &= load_one(load, gl.DeleteTextures, "glDeleteTextures", error);
  ok &= load_one(load, gl.BindTexture, "glBindTexture", error);
  ok &= load_one(load, gl.ActiveTexture, "glActiveTexture", error);
  ok &= load_one(load, gl.TexImage2D, "glTexImage2D", error);
  ok &= load_one(load, gl.TexParameteri, "glTexParameteri", error);
  if (!ok) return false;

  GLint major = 0, minor = 0;
  gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  gl.GetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor >= 43 || has_gl_extension(gl, "GL_KHR_debug")) {
    std::string ignored;
    if (!load_one(load, gl.DebugMessageCallback, "glDebugMessageCallback", ignored) ||
        !load_one(load, gl.DebugMessageControl, "glDebugMessageControl", ignored)) {
      gl.DebugMessageCallback = nullptr;
      gl.DebugMessageControl = nullptr;
    }
  }
  return true;
}

}  // namespace curtain::render
