// Draws the cloth with OpenGL 3.3 core: one VBO of line vertices (two per live link),
// refilled from the ClothView each frame, and one shader that maps world px into the
// letterboxed viewport. Reads the snapshot only; owns nothing but its GL objects.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/framing.hpp"
#include "render/gl_api.hpp"
#include "render/style.hpp"
#include "server/sim/cloth_view.hpp"

namespace curtain::render {

class ClothRenderer {
 public:
  // Compiles the shader and creates the buffers; needs the context current. Returns
  // nullptr with `error` set when the shader does not build.
  static std::unique_ptr<ClothRenderer> create(const GlApi& gl, std::string& error);
  ~ClothRenderer();
  ClothRenderer(const ClothRenderer&) = delete;
  ClothRenderer& operator=(const ClothRenderer&) = delete;

  // Replaces the VBO's contents with the live links of `view` (interpolated per `style`).
  void upload(const sim::ClothView& view, const Style& style);
  // Clears the whole framebuffer (bars included) to the background and draws the uploaded
  // links into the world box. Drawing again without an upload repeats the same frame,
  // which is how a screenshot is taken after the frame has been swapped away.
  // `px_per_point` scales the line width on high-density screens.
  void draw(const Letterbox& box, int framebuffer_w, int framebuffer_h, const Style& style, float px_per_point) const;

  std::size_t uploaded_links() const { return vertex_count_ / 2; }

 private:
  explicit ClothRenderer(const GlApi& gl) : gl_(gl) {}

  const GlApi& gl_;
  GLuint program_ = 0;
  GLuint vertex_array_ = 0;
  GLuint vertex_buffer_ = 0;
  GLint world_size_uniform_ = -1;
  GLint colour_uniform_ = -1;
  GLsizeiptr buffer_capacity_bytes_ = 0;
  GLsizei vertex_count_ = 0;
  float line_width_range_[2] = {1.0f, 1.0f};  // what glLineWidth accepts here
  std::vector<float> segments_;               // scratch, reused every frame
};

}  // namespace curtain::render
