#include "render/cloth_renderer.hpp"

#include <algorithm>

#include "render/link_segments.hpp"

namespace curtain::render {
namespace {

constexpr GLuint kPositionAttribute = 0;

// World px → clip space of the world box's viewport. World y grows downwards.
constexpr const char* kVertexShader = R"(#version 330 core
in vec2 world_position;
uniform vec2 world_size;
void main() {
  vec2 unit = world_position / world_size;
  gl_Position = vec4(unit.x * 2.0 - 1.0, 1.0 - unit.y * 2.0, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
uniform vec4 line_colour;
out vec4 fragment_colour;
void main() { fragment_colour = line_colour; }
)";

GLuint compile(const GlApi& gl, GLenum stage, const char* source, std::string& error) {
  const GLuint shader = gl.CreateShader(stage);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  char log[1024] = {};
  gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
  error = std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log;
  gl.DeleteShader(shader);
  return 0;
}

float channel(std::uint8_t value) { return static_cast<float>(value) / 255.0f; }

}  // namespace

std::unique_ptr<ClothRenderer> ClothRenderer::create(const GlApi& gl, std::string& error) {
  std::unique_ptr<ClothRenderer> renderer(new ClothRenderer(gl));
  const GLuint vertex = compile(gl, GL_VERTEX_SHADER, kVertexShader, error);
  if (vertex == 0) return nullptr;
  const GLuint fragment = compile(gl, GL_FRAGMENT_SHADER, kFragmentShader, error);
  if (fragment == 0) {
    gl.DeleteShader(vertex);
    return nullptr;
  }
  renderer->program_ = gl.CreateProgram();
  gl.AttachShader(renderer->program_, vertex);
  gl.AttachShader(renderer->program_, fragment);
  gl.BindAttribLocation(renderer->program_, kPositionAttribute, "world_position");
  gl.LinkProgram(renderer->program_);
  gl.DeleteShader(vertex);  // flagged now, freed with the program
  gl.DeleteShader(fragment);
  GLint linked = GL_FALSE;
  gl.GetProgramiv(renderer->program_, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    char log[1024] = {};
    gl.GetProgramInfoLog(renderer->program_, sizeof log, nullptr, log);
    error = std::string("shader link: ") + log;
    return nullptr;  // the destructor deletes the program
  }
  renderer->world_size_uniform_ = gl.GetUniformLocation(renderer->program_, "world_size");
  renderer->colour_uniform_ = gl.GetUniformLocation(renderer->program_, "line_colour");

  gl.GenVertexArrays(1, &renderer->vertex_array_);
  gl.GenBuffers(1, &renderer->vertex_buffer_);
  gl.BindVertexArray(renderer->vertex_array_);
  gl.BindBuffer(GL_ARRAY_BUFFER, renderer->vertex_buffer_);
  gl.EnableVertexAttribArray(kPositionAttribute);
  gl.VertexAttribPointer(kPositionAttribute, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  gl.BindVertexArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);

  // Core contexts that are not forward-compatible accept wide lines; ask how wide.
  gl.GetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, renderer->line_width_range_);
  return renderer;
}

ClothRenderer::~ClothRenderer() {
  if (vertex_buffer_ != 0) gl_.DeleteBuffers(1, &vertex_buffer_);
  if (vertex_array_ != 0) gl_.DeleteVertexArrays(1, &vertex_array_);
  if (program_ != 0) gl_.DeleteProgram(program_);
}

void ClothRenderer::upload(const sim::ClothView& view, const Style& style) {
  build_link_segments(view, style.interpolate, segments_);
  vertex_count_ = static_cast<GLsizei>(segments_.size() / 2);
  if (segments_.empty()) return;

  const auto bytes = static_cast<GLsizeiptr>(segments_.size() * sizeof(float));
  gl_.BindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  if (bytes > buffer_capacity_bytes_) {
    // Grow by half again so a cloth being torn does not reallocate every frame.
    buffer_capacity_bytes_ = bytes + bytes / 2;
  }
  // Orphan the old storage so the driver need not wait for last frame's draw to finish.
  gl_.BufferData(GL_ARRAY_BUFFER, buffer_capacity_bytes_, nullptr, GL_STREAM_DRAW);
  gl_.BufferSubData(GL_ARRAY_BUFFER, 0, bytes, segments_.data());
  gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
}

void ClothRenderer::draw(const Letterbox& box, int framebuffer_w, int framebuffer_h, const Style& style,
                         float px_per_point) const {
  gl_.Disable(GL_BLEND);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(0, 0, framebuffer_w, framebuffer_h);
  gl_.ClearColor(channel(style.background.r), channel(style.background.g), channel(style.background.b), 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  if (box.empty() || vertex_count_ == 0) return;

  // GL counts rows from the bottom; the letterbox from the top.
  const GLint bottom = framebuffer_h - box.top - box.height;
  gl_.Viewport(box.left, bottom, box.width, box.height);
  // Wide lines may reach past the viewport; the scissor keeps them out of the bars.
  gl_.Enable(GL_SCISSOR_TEST);
  gl_.Scissor(box.left, bottom, box.width, box.height);
  gl_.UseProgram(program_);
  gl_.Uniform2f(world_size_uniform_, box.world_width, box.world_height);
  gl_.Uniform4f(colour_uniform_, channel(style.line.r), channel(style.line.g), channel(style.line.b), 1.0f);
  gl_.LineWidth(std::clamp(style.line_width * px_per_point, line_width_range_[0], line_width_range_[1]));
  gl_.BindVertexArray(vertex_array_);
  gl_.DrawArrays(GL_LINES, 0, vertex_count_);
  gl_.BindVertexArray(0);
  gl_.UseProgram(0);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(0, 0, framebuffer_w, framebuffer_h);
}

}  // namespace curtain::render
