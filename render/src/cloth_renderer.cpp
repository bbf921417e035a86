#include "cloth_renderer.hpp"

#include <algorithm>

#include "gl_program.hpp"
#include "link_segments.hpp"

namespace curtain::render {
namespace {

constexpr GLuint kPositionAttribute = 0;
constexpr GLuint kUvAttribute = 1;
constexpr GLuint kShadeAttribute = 2;

// World px → clip space of the world box's viewport. World y grows downwards.
constexpr const char* kVertexShader = R"(#version 330 core
in vec2 world_position;
uniform vec2 world_size;
uniform vec2 world_origin;
void main() {
  vec2 unit = (world_position - world_origin) / world_size;
  gl_Position = vec4(unit.x * 2.0 - 1.0, 1.0 - unit.y * 2.0, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
uniform vec4 line_color;
out vec4 fragment_color;
void main() { fragment_color = line_color; }
)";

// The triangles: world px as above, the texture coordinate and the shade (cloth_mesh.hpp)
// passed on. The shade is one value per triangle, so it is not interpolated.
constexpr const char* kMeshVertexShader = R"(#version 330 core
in vec2 world_position;
in vec2 uv;
in float shade;
uniform vec2 world_size;
uniform vec2 world_origin;
out vec2 v_uv;
flat out float v_shade;
void main() {
  vec2 unit = (world_position - world_origin) / world_size;
  gl_Position = vec4(unit.x * 2.0 - 1.0, 1.0 - unit.y * 2.0, 0.0, 1.0);
  v_uv = uv;
  v_shade = shade;
}
)";

// style.hpp's shade_color, as the CPU rasteriser computes it.
constexpr const char* kMeshFragmentShader = R"(#version 330 core
in vec2 v_uv;
flat in float v_shade;
uniform bool use_texture;
uniform sampler2D image;
uniform vec3 front_color;
uniform vec3 back_color;
uniform bool back_is_color;
uniform float back_darkening;
out vec4 fragment_color;
void main() {
  vec3 base = use_texture ? texture(image, v_uv).rgb : front_color;
  float b = abs(v_shade);
  if (v_shade < 0.0) base = back_is_color ? back_color : base * back_darkening;
  fragment_color = vec4(base * b, 1.0);
}
)";

// Compiles and links one program into `program` (0 on failure), the attributes bound to
// their fixed locations.
bool build_program(const GlApi& gl, const char* vertex_source, const char* fragment_source, GLuint& program,
                   std::string& error) {
  program = link_program(gl, vertex_source, fragment_source,
                         {{kPositionAttribute, "world_position"}, {kUvAttribute, "uv"}, {kShadeAttribute, "shade"}}, "",
                         error);
  return program != 0;
}

// x, y, u, v, shade per vertex, as cloth_mesh.hpp lays them out.
void mesh_attributes(const GlApi& gl) {
  constexpr GLsizei stride = kMeshFloatsPerVertex * sizeof(float);
  gl.EnableVertexAttribArray(kPositionAttribute);
  gl.VertexAttribPointer(kPositionAttribute, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
  gl.EnableVertexAttribArray(kUvAttribute);
  gl.VertexAttribPointer(kUvAttribute, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(2 * sizeof(float)));
  gl.EnableVertexAttribArray(kShadeAttribute);
  gl.VertexAttribPointer(kShadeAttribute, 1, GL_FLOAT, GL_FALSE, stride,
                         reinterpret_cast<const void*>(4 * sizeof(float)));
}

}  // namespace

std::unique_ptr<ClothRenderer> ClothRenderer::create(const GlApi& gl, std::string& error) {
  std::unique_ptr<ClothRenderer> renderer(new ClothRenderer(gl));
  // On failure the destructor deletes whatever was made.
  if (!build_program(gl, kVertexShader, kFragmentShader, renderer->program_, error)) return nullptr;
  if (!build_program(gl, kMeshVertexShader, kMeshFragmentShader, renderer->mesh_program_, error)) return nullptr;
  renderer->world_size_uniform_ = gl.GetUniformLocation(renderer->program_, "world_size");
  renderer->color_uniform_ = gl.GetUniformLocation(renderer->program_, "line_color");
  renderer->world_origin_uniform_ = gl.GetUniformLocation(renderer->program_, "world_origin");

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

  const GLuint program = renderer->mesh_program_;
  renderer->mesh_world_size_uniform_ = gl.GetUniformLocation(program, "world_size");
  renderer->mesh_world_origin_uniform_ = gl.GetUniformLocation(program, "world_origin");
  renderer->mesh_use_texture_uniform_ = gl.GetUniformLocation(program, "use_texture");
  renderer->mesh_image_uniform_ = gl.GetUniformLocation(program, "image");
  renderer->mesh_front_uniform_ = gl.GetUniformLocation(program, "front_color");
  renderer->mesh_back_uniform_ = gl.GetUniformLocation(program, "back_color");
  renderer->mesh_back_is_color_uniform_ = gl.GetUniformLocation(program, "back_is_color");
  renderer->mesh_back_darkening_uniform_ = gl.GetUniformLocation(program, "back_darkening");
  gl.GenVertexArrays(1, &renderer->mesh_vertex_array_);
  gl.GenBuffers(1, &renderer->mesh_vertex_buffer_);
  gl.BindVertexArray(renderer->mesh_vertex_array_);
  gl.BindBuffer(GL_ARRAY_BUFFER, renderer->mesh_vertex_buffer_);
  mesh_attributes(gl);

  // The backdrop: two triangles over the unit square, drawn with world_size (1, 1), so it
  // fills the world box's viewport whatever the world's size.
  static constexpr float kQuad[] = {0, 0, 0, 0, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1,
                                    1, 0, 1, 0, 1, 1, 1, 1, 1, 1, 0, 1, 0, 1, 1};
  gl.GenVertexArrays(1, &renderer->quad_vertex_array_);
  gl.GenBuffers(1, &renderer->quad_vertex_buffer_);
  gl.BindVertexArray(renderer->quad_vertex_array_);
  gl.BindBuffer(GL_ARRAY_BUFFER, renderer->quad_vertex_buffer_);
  gl.BufferData(GL_ARRAY_BUFFER, sizeof kQuad, kQuad, GL_STATIC_DRAW);
  mesh_attributes(gl);
  gl.BindVertexArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);

  gl.GenTextures(1, &renderer->cloth_texture_.name);
  gl.GenTextures(1, &renderer->backdrop_texture_.name);
  GLint max_size = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  renderer->max_texture_size_ = max_size;
  return renderer;
}

ClothRenderer::~ClothRenderer() {
  if (vertex_buffer_ != 0) gl_.DeleteBuffers(1, &vertex_buffer_);
  if (vertex_array_ != 0) gl_.DeleteVertexArrays(1, &vertex_array_);
  if (program_ != 0) gl_.DeleteProgram(program_);
  if (mesh_vertex_buffer_ != 0) gl_.DeleteBuffers(1, &mesh_vertex_buffer_);
  if (mesh_vertex_array_ != 0) gl_.DeleteVertexArrays(1, &mesh_vertex_array_);
  if (quad_vertex_buffer_ != 0) gl_.DeleteBuffers(1, &quad_vertex_buffer_);
  if (quad_vertex_array_ != 0) gl_.DeleteVertexArrays(1, &quad_vertex_array_);
  if (mesh_program_ != 0) gl_.DeleteProgram(mesh_program_);
  if (cloth_texture_.name != 0) gl_.DeleteTextures(1, &cloth_texture_.name);
  if (backdrop_texture_.name != 0) gl_.DeleteTextures(1, &backdrop_texture_.name);
}

void ClothRenderer::upload_texture(Texture& texture, const ImageSlot& slot) {
  if (texture.generation == slot.generation() && texture.generation != 0) return;
  texture.generation = slot.generation();
  const RgbImage* image = slot.image();
  texture.present = image != nullptr;
  if (image == nullptr) return;
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, texture.name);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);  // RGB rows are not 4-byte multiples
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image->width, image->height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 image->pixels.data());
  // No mipmaps: the CPU rasteriser samples the same single level (GL_LINEAR), so the
  // headless picture matches the window's.
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
}

void ClothRenderer::set_images(const ClothImages& images) {
  upload_texture(cloth_texture_, images.texture);
  upload_texture(backdrop_texture_, images.backdrop);
}

void ClothRenderer::upload(const sim::ClothView& view, const Style& style) {
  mesh_style_ = style.cloth != ClothStyle::lines;
  if (mesh_style_) {
    mesh_.build(view, style.interpolate, style.fold_shading);
    const std::vector<float>& v = mesh_.vertices();
    mesh_vertex_count_ = static_cast<GLsizei>(v.size() / kMeshFloatsPerVertex);
    vertex_count_ = 0;
    if (v.empty()) return;
    const auto bytes = static_cast<GLsizeiptr>(v.size() * sizeof(float));
    gl_.BindBuffer(GL_ARRAY_BUFFER, mesh_vertex_buffer_);
    if (bytes > mesh_capacity_bytes_) mesh_capacity_bytes_ = bytes + bytes / 2;
    gl_.BufferData(GL_ARRAY_BUFFER, mesh_capacity_bytes_, nullptr, GL_STREAM_DRAW);
    gl_.BufferSubData(GL_ARRAY_BUFFER, 0, bytes, v.data());
    gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
    return;
  }
  mesh_vertex_count_ = 0;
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
                         float px_per_point, const WorldWindow& window) const {
  gl_.Disable(GL_BLEND);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(0, 0, framebuffer_w, framebuffer_h);
  // The bars in render.letterbox_color, the world box in the background color.
  gl_.ClearColor(style.letterbox.r, style.letterbox.g, style.letterbox.b, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  if (box.empty()) return;
  // GL counts rows from the bottom; the letterbox from the top.
  const GLint bottom = framebuffer_h - box.top - box.height;
  // Wide lines may reach past the viewport; the scissor keeps them out of the bars.
  gl_.Enable(GL_SCISSOR_TEST);
  gl_.Scissor(box.left, bottom, box.width, box.height);
  gl_.ClearColor(style.background.r, style.background.g, style.background.b, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  const bool backdrop = backdrop_texture_.present;
  const bool cloth = mesh_style_ ? mesh_vertex_count_ > 0 : vertex_count_ > 0;
  if (!backdrop && !cloth) {
    gl_.Disable(GL_SCISSOR_TEST);
    return;
  }
  gl_.Viewport(box.left, bottom, box.width, box.height);
  if (backdrop) {
    Style plain = style;
    plain.back_is_color = false;
    // The quad covers the unit square; a window shows its part of it.
    const bool part = window.world_width > 0.0f && window.world_height > 0.0f;
    use_mesh_program(plain, backdrop_texture_.name, part ? box.world_width / window.world_width : 1.0f,
                     part ? box.world_height / window.world_height : 1.0f, part ? window.x / window.world_width : 0.0f,
                     part ? window.y / window.world_height : 0.0f);
    gl_.BindVertexArray(quad_vertex_array_);
    gl_.DrawArrays(GL_TRIANGLES, 0, 6);
  }
  if (mesh_style_ && cloth) {
    const bool textured = style.cloth == ClothStyle::textured && cloth_texture_.present;
    use_mesh_program(style, textured ? cloth_texture_.name : 0, box.world_width, box.world_height, window.x, window.y);
    gl_.BindVertexArray(mesh_vertex_array_);
    gl_.DrawArrays(GL_TRIANGLES, 0, mesh_vertex_count_);
  } else if (cloth) {
    gl_.UseProgram(program_);
    gl_.Uniform2f(world_size_uniform_, box.world_width, box.world_height);
    gl_.Uniform2f(world_origin_uniform_, window.x, window.y);
    gl_.Uniform4f(color_uniform_, style.line.r, style.line.g, style.line.b, 1.0f);
    gl_.LineWidth(std::clamp(style.line_width * px_per_point, line_width_range_[0], line_width_range_[1]));
    gl_.BindVertexArray(vertex_array_);
    gl_.DrawArrays(GL_LINES, 0, vertex_count_);
  }
  gl_.BindVertexArray(0);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
  gl_.UseProgram(0);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(0, 0, framebuffer_w, framebuffer_h);
}

void ClothRenderer::use_mesh_program(const Style& style, GLuint texture, float world_w, float world_h, float origin_x,
                                     float origin_y) const {
  gl_.UseProgram(mesh_program_);
  gl_.Uniform2f(mesh_world_size_uniform_, world_w, world_h);
  gl_.Uniform2f(mesh_world_origin_uniform_, origin_x, origin_y);
  gl_.Uniform1i(mesh_use_texture_uniform_, texture != 0 ? 1 : 0);
  gl_.Uniform1i(mesh_image_uniform_, 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, texture);
  gl_.Uniform3f(mesh_front_uniform_, style.front.r, style.front.g, style.front.b);
  gl_.Uniform3f(mesh_back_uniform_, style.back.r, style.back.g, style.back.b);
  gl_.Uniform1i(mesh_back_is_color_uniform_, style.back_is_color ? 1 : 0);
  gl_.Uniform1f(mesh_back_darkening_uniform_, kBackDarkening);
}

}  // namespace curtain::render
