#include "output_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gl_program.hpp"

namespace curtain::render {
namespace {

constexpr Color kProjectorBlack{0.0f, 0.0f, 0.0f};     // where no output's picture lands
constexpr Color kTestPatternColor{0.0f, 0.85f, 1.0f};  // warp mode's pattern over the aimed output

constexpr GLuint kPosition = 0;
constexpr GLuint kUv = 1;

// The mesh in output px onto the output's viewport; the picture's rows go bottom-up (GL).
constexpr const char* kWarpVertex = R"(#version 330 core
in vec2 position;
in vec2 uv;
uniform vec2 output_size;
out vec2 v_uv;
void main() {
  vec2 unit = position / output_size;
  gl_Position = vec4(unit.x * 2.0 - 1.0, 1.0 - unit.y * 2.0, 0.0, 1.0);
  v_uv = uv;
}
)";

// warp.hpp's EdgeBlend::apply, per channel, as the CPU rasteriser computes it, after the
// lines that define EDGE0 .. EDGE3: which edges (left, top, right, bottom) have a band. One
// program per set of edges, so a pixel takes the powers of its output's bands only:
// llvmpipe runs both sides of a branch, and each power costs about as much as the sampling.
constexpr const char* kWarpFragment = R"(
in vec2 v_uv;
uniform sampler2D picture;
uniform vec4 band;       // left, top, right, bottom: fractions of the world rectangle
uniform vec4 exponent;
uniform vec4 gamma;
uniform vec4 luminance;
uniform vec3 gain;        // red, green, blue
uniform vec3 black_lift;
out vec4 fragment_color;
float edge(float distance, int e) {
  float a = clamp(distance / band[e], 0.0, 1.0);
  float low = a < 0.5 ? 1.0 : 0.0;
  float p = pow(mix(2.0 * (1.0 - a), 2.0 * a, low), exponent[e]);
  float curve = mix(1.0 - (1.0 - luminance[e]) * p, luminance[e] * p, low);
  return pow(max(curve, 0.0), 1.0 / gamma[e]);
}
void main() {
  vec3 c = texture(picture, vec2(v_uv.x, 1.0 - v_uv.y)).rgb;
  float f = 1.0;
#if EDGE0
  f *= edge(v_uv.x, 0);
#endif
#if EDGE1
  f *= edge(v_uv.y, 1);
#endif
#if EDGE2
  f *= edge(1.0 - v_uv.x, 2);
#endif
#if EDGE3
  f *= edge(1.0 - v_uv.y, 3);
#endif
  fragment_color = vec4(clamp(black_lift + (1.0 - black_lift) * gain * c * f, 0.0, 1.0), 1.0);
}
)";

constexpr const char* kLineVertex = R"(#version 330 core
in vec2 position;
uniform vec2 world_origin;
uniform vec2 world_size;
void main() {
  vec2 unit = (position - world_origin) / world_size;
  gl_Position = vec4(unit.x * 2.0 - 1.0, 1.0 - unit.y * 2.0, 0.0, 1.0);
}
)";

constexpr const char* kLineFragment = R"(#version 330 core
uniform vec4 color;
out vec4 fragment_color;
void main() { fragment_color = color; }
)";

GLuint link(const GlApi& gl, const char* vertex_source, const char* fragment_source, std::string& error) {
  return link_program(gl, vertex_source, fragment_source, {{kPosition, "position"}, {kUv, "uv"}}, "output ", error);
}

float f(double v) { return static_cast<float>(v); }

void add_segment(std::vector<float>& lines, double x0, double y0, double x1, double y1) {
  lines.insert(lines.end(), {f(x0), f(y0), f(x1), f(y1)});
}

// The world rectangle's outline and a grid of tenths across it, world px.
void test_pattern_lines(const Rect2& r, std::vector<float>& lines) {
  for (int k = 0; k <= 10; ++k) {
    const double x = r.x + r.w * k / 10.0, y = r.y + r.h * k / 10.0;
    add_segment(lines, x, r.y, x, r.bottom());
    add_segment(lines, r.x, y, r.right(), y);
  }
}

}  // namespace

std::unique_ptr<OutputRenderer> OutputRenderer::create(const GlApi& gl, std::string& error) {
  std::unique_ptr<OutputRenderer> r(new OutputRenderer(gl));
  // The program without a band; the others are made when an output first needs them.
  if (!r->make_warp_program(0, error)) return nullptr;
  r->line_program_ = link(gl, kLineVertex, kLineFragment, error);
  if (r->line_program_ == 0) return nullptr;
  r->line_origin_uniform_ = gl.GetUniformLocation(r->line_program_, "world_origin");
  r->line_size_uniform_ = gl.GetUniformLocation(r->line_program_, "world_size");
  r->line_color_uniform_ = gl.GetUniformLocation(r->line_program_, "color");
  gl.GenVertexArrays(1, &r->line_array_);
  gl.GenBuffers(1, &r->line_buffer_);
  gl.BindVertexArray(r->line_array_);
  gl.BindBuffer(GL_ARRAY_BUFFER, r->line_buffer_);
  gl.EnableVertexAttribArray(kPosition);
  gl.VertexAttribPointer(kPosition, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  gl.BindVertexArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
  return r;
}

OutputRenderer::~OutputRenderer() {
  for (Target& t : targets_) free_target(t);
  if (line_buffer_ != 0) gl_.DeleteBuffers(1, &line_buffer_);
  if (line_array_ != 0) gl_.DeleteVertexArrays(1, &line_array_);
  for (const WarpProgram& w : warp_programs_) {
    if (w.program != 0) gl_.DeleteProgram(w.program);
  }
  if (line_program_ != 0) gl_.DeleteProgram(line_program_);
}

bool OutputRenderer::make_warp_program(unsigned edges, std::string& error) {
  WarpProgram& w = warp_programs_[edges];
  std::string source = "#version 330 core\n";
  for (unsigned e = 0; e < 4; ++e) {
    source += "#define EDGE" + std::to_string(e) + ((edges & (1u << e)) != 0 ? " 1\n" : " 0\n");
  }
  source += kWarpFragment;
  w.program = link(gl_, kWarpVertex, source.c_str(), error);
  if (w.program == 0) return false;
  w.size = gl_.GetUniformLocation(w.program, "output_size");
  w.picture = gl_.GetUniformLocation(w.program, "picture");
  w.band = gl_.GetUniformLocation(w.program, "band");
  w.exponent = gl_.GetUniformLocation(w.program, "exponent");
  w.gamma = gl_.GetUniformLocation(w.program, "gamma");
  w.luminance = gl_.GetUniformLocation(w.program, "luminance");
  w.gain = gl_.GetUniformLocation(w.program, "gain");
  w.lift = gl_.GetUniformLocation(w.program, "black_lift");
  return true;
}

void OutputRenderer::free_target(Target& t) {
  if (t.framebuffer != 0) gl_.DeleteFramebuffers(1, &t.framebuffer);
  if (t.texture != 0) gl_.DeleteTextures(1, &t.texture);
  if (t.mesh_buffer != 0) gl_.DeleteBuffers(1, &t.mesh_buffer);
  if (t.mesh_array != 0) gl_.DeleteVertexArrays(1, &t.mesh_array);
  t.framebuffer = t.texture = t.mesh_buffer = t.mesh_array = 0;
}

void OutputRenderer::make_target(Target& t) {
  const Warp& warp = t.pass.warp;
  gl_.GenTextures(1, &t.texture);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, t.texture);
  // RGBA: llvmpipe renders into 4-byte texels much faster than into 3-byte ones.
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, warp.width, warp.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
  gl_.GenFramebuffers(1, &t.framebuffer);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture, 0);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);

  const WarpMesh mesh = build_warp_mesh(warp);
  gl_.GenVertexArrays(1, &t.mesh_array);
  gl_.GenBuffers(1, &t.mesh_buffer);
  gl_.BindVertexArray(t.mesh_array);
  gl_.BindBuffer(GL_ARRAY_BUFFER, t.mesh_buffer);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)), mesh.vertices.data(),
                 GL_STATIC_DRAW);
  constexpr GLsizei stride = 4 * sizeof(float);
  gl_.EnableVertexAttribArray(kPosition);
  gl_.VertexAttribPointer(kPosition, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
  gl_.EnableVertexAttribArray(kUv);
  gl_.VertexAttribPointer(kUv, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(2 * sizeof(float)));
  gl_.BindVertexArray(0);
  gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
  t.mesh_vertices = static_cast<GLsizei>(mesh.vertices.size() / 4);
}

void OutputRenderer::set_outputs(const std::vector<OutputPass>& outputs) {
  auto same_geometry = [](const OutputPass& a, const OutputPass& b) {
    const Warp &x = a.warp, &y = b.warp;
    if (x.width != y.width || x.height != y.height || x.columns != y.columns || x.rows != y.rows) return false;
    if (x.pin.m != y.pin.m || x.content.size() != y.content.size()) return false;
    for (std::size_t i = 0; i < x.content.size(); ++i) {
      if (x.content[i].x != y.content[i].x || x.content[i].y != y.content[i].y) return false;
    }
    return true;
  };
  for (std::size_t i = outputs.size(); i < targets_.size(); ++i) free_target(targets_[i]);
  targets_.resize(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    Target& t = targets_[i];
    const bool rebuild = t.framebuffer == 0 || !same_geometry(t.pass, outputs[i]);
    t.pass = outputs[i];
    if (rebuild) {
      free_target(t);
      make_target(t);
    }
  }
}

void OutputRenderer::draw_world_lines(const Target& t, const sim::ClothView& view, const Style& style) {
  const Rect2& r = t.pass.warp.world;
  auto draw = [&](Color color) {
    if (lines_.empty()) return;
    gl_.BindBuffer(GL_ARRAY_BUFFER, line_buffer_);
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines_.size() * sizeof(float)), lines_.data(),
                   GL_STREAM_DRAW);
    gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
    gl_.Uniform4f(line_color_uniform_, color.r, color.g, color.b, 1.0f);
    gl_.BindVertexArray(line_array_);
    gl_.DrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines_.size() / 2));
    gl_.BindVertexArray(0);
  };
  gl_.UseProgram(line_program_);
  gl_.Uniform2f(line_origin_uniform_, f(r.x), f(r.y));
  gl_.Uniform2f(line_size_uniform_, f(r.w), f(r.h));
  gl_.LineWidth(1.0f);
  if (style.markers) {
    // Each marker's ring, as the window's overlay draws it, but in world px so it is warped.
    const double px_per_world = t.pass.warp.width / r.w;
    for (const sim::PointerMarker& m : view.pointers) {
      lines_.clear();
      const MarkerLook look = marker_look(m.action, view.influence_radius, view.tear_radius);
      const double radius = std::max<double>(look.radius_world, kMarkerMinRingPx / px_per_world);
      constexpr int kSides = 48;
      for (int k = 0; k < kSides; ++k) {
        const double a0 = 2 * std::numbers::pi * k / kSides, a1 = 2 * std::numbers::pi * (k + 1) / kSides;
        add_segment(lines_, m.x + radius * std::cos(a0), m.y + radius * std::sin(a0), m.x + radius * std::cos(a1),
                    m.y + radius * std::sin(a1));
      }
      draw(look.color);
    }
  }
  if (t.pass.test_pattern) {
    lines_.clear();
    test_pattern_lines(r, lines_);
    draw(kTestPatternColor);
  }
  gl_.UseProgram(0);
}

void OutputRenderer::draw_warped(const Target& t, int framebuffer_h) {
  const OutputPass& p = t.pass;
  gl_.Viewport(p.left, framebuffer_h - p.top - p.warp.height, p.warp.width, p.warp.height);
  unsigned edges = 0;
  for (unsigned e = 0; e < 4; ++e) edges |= p.blend.band[e] > 0.0 ? 1u << e : 0u;
  std::string error;
  if (warp_programs_[edges].program == 0 && !make_warp_program(edges, error)) edges = 0;  // drawn unblended
  const WarpProgram& w = warp_programs_[edges];
  gl_.UseProgram(w.program);
  gl_.Uniform2f(w.size, static_cast<float>(p.warp.width), static_cast<float>(p.warp.height));
  gl_.Uniform1i(w.picture, 0);
  auto vec4 = [&](GLint uniform, const std::array<double, 4>& v) {
    const float values[4] = {f(v[0]), f(v[1]), f(v[2]), f(v[3])};
    gl_.Uniform4fv(uniform, 1, values);
  };
  vec4(w.band, p.blend.band);
  vec4(w.exponent, p.blend.exponent);
  vec4(w.gamma, p.blend.gamma);
  vec4(w.luminance, p.blend.luminance);
  gl_.Uniform3f(w.gain, f(p.blend.gain[0]), f(p.blend.gain[1]), f(p.blend.gain[2]));
  gl_.Uniform3f(w.lift, f(p.blend.black_lift[0]), f(p.blend.black_lift[1]), f(p.blend.black_lift[2]));
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, t.texture);
  gl_.BindVertexArray(t.mesh_array);
  gl_.DrawArrays(GL_TRIANGLES, 0, t.mesh_vertices);
  gl_.BindVertexArray(0);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
  gl_.UseProgram(0);
}

void OutputRenderer::draw(const ClothRenderer& cloth, const sim::ClothView& view, const Style& style, int framebuffer_w,
                          int framebuffer_h, float px_per_point) {
  for (const Target& t : targets_) {
    const Warp& warp = t.pass.warp;
    gl_.BindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
    Letterbox whole;
    whole.width = warp.width;
    whole.height = warp.height;
    whole.world_width = f(warp.world.w);
    whole.world_height = f(warp.world.h);
    const WorldWindow window{f(warp.world.x), f(warp.world.y), view.world_width, view.world_height};
    cloth.draw(whole, warp.width, warp.height, style, px_per_point, window);
    gl_.Viewport(0, 0, warp.width, warp.height);
    draw_world_lines(t, view, style);
  }
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Disable(GL_BLEND);
  gl_.Viewport(0, 0, framebuffer_w, framebuffer_h);
  gl_.ClearColor(kProjectorBlack.r, kProjectorBlack.g, kProjectorBlack.b, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  for (const Target& t : targets_) draw_warped(t, framebuffer_h);
  gl_.Viewport(0, 0, framebuffer_w, framebuffer_h);
}

}  // namespace curtain::render
