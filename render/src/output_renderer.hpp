// The window's GL pass for [[render.output]] tables: each output's part of the world drawn
// into an off-screen texture of the output's size (the cloth renderer, then the markers
// and, while aiming, the test pattern as world lines), and that texture resampled through
// the output's warp mesh into its rectangle of the window, with the edge blend, gain and
// black lift in the fragment shader (Cinder-Warping's blend, per edge).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cloth_renderer.hpp"
#include "curtain/render/warp.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "gl_api.hpp"
#include "style.hpp"

namespace curtain::render {

// One output as the window draws it.
struct OutputPass {
  int left = 0, top = 0;  // its rectangle in the framebuffer, px from the top left
  Warp warp;              // width × height: the rectangle's size
  EdgeBlend blend;
  bool test_pattern = false;  // the world rectangle's outline and a grid, while aiming
};

class OutputRenderer {
 public:
  static std::unique_ptr<OutputRenderer> create(const GlApi& gl, std::string& error);
  ~OutputRenderer();
  OutputRenderer(const OutputRenderer&) = delete;
  OutputRenderer& operator=(const OutputRenderer&) = delete;

  // Takes the outputs; a target or mesh is made again only for an output whose size or
  // warp changed.
  void set_outputs(const std::vector<OutputPass>& outputs);
  // Draws every output into the framebuffer (black where no output's picture lands).
  // `view` gives the markers; `cloth` must have the frame uploaded.
  void draw(const ClothRenderer& cloth, const sim::ClothView& view, const Style& style, int framebuffer_w,
            int framebuffer_h, float px_per_point);

 private:
  explicit OutputRenderer(const GlApi& gl) : gl_(gl) {}
  struct Target {
    OutputPass pass;
    GLuint framebuffer = 0, texture = 0;
    GLuint mesh_array = 0, mesh_buffer = 0;
    GLsizei mesh_vertices = 0;
  };
  void make_target(Target& target);
  void free_target(Target& target);
  void draw_world_lines(const Target& target, const sim::ClothView& view, const Style& style);
  void draw_warped(const Target& target, int framebuffer_h);

  const GlApi& gl_;
  std::vector<Target> targets_;
  // The resampling pass for each set of blended edges (bit e: edge e has a band).
  struct WarpProgram {
    GLuint program = 0;
    GLint size = -1, picture = -1, band = -1, exponent = -1, gamma = -1, luminance = -1, gain = -1, lift = -1;
  };
  std::array<WarpProgram, 16> warp_programs_{};
  bool make_warp_program(unsigned edges, std::string& error);
  GLuint line_program_ = 0;
  GLuint line_array_ = 0, line_buffer_ = 0;
  std::vector<float> lines_;  // scratch: x, y pairs in world px
  GLint line_origin_uniform_ = -1, line_size_uniform_ = -1, line_color_uniform_ = -1;
};

}  // namespace curtain::render
