#include "gl_program.hpp"

namespace curtain::render {
namespace {

GLuint compile(const GlApi& gl, GLenum stage, const char* source, const std::string& what, std::string& error) {
  const GLuint shader = gl.CreateShader(stage);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  char log[1024] = {};
  gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
  error = what + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log;
  gl.DeleteShader(shader);
  return 0;
}

}  // namespace

GLuint link_program(const GlApi& gl, const char* vertex_source, const char* fragment_source,
                    std::initializer_list<AttributeLocation> attributes, const std::string& what, std::string& error) {
  const GLuint vertex = compile(gl, GL_VERTEX_SHADER, vertex_source, what, error);
  if (vertex == 0) return 0;
  const GLuint fragment = compile(gl, GL_FRAGMENT_SHADER, fragment_source, what, error);
  if (fragment == 0) {
    gl.DeleteShader(vertex);
    return 0;
  }
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vertex);
  gl.AttachShader(program, fragment);
  for (const AttributeLocation& a : attributes) gl.BindAttribLocation(program, a.location, a.name);
  gl.LinkProgram(program);
  gl.DeleteShader(vertex);  // flagged now, freed with the program
  gl.DeleteShader(fragment);
  GLint linked = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
  if (linked == GL_TRUE) return program;
  char log[1024] = {};
  gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
  error = what + "shader link: " + log;
  gl.DeleteProgram(program);
  return 0;
}

}  // namespace curtain::render
