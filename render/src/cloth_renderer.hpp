// Draws the cloth with OpenGL 3.3 core: in "lines", one VBO of line vertices (two per live
// link); in "shaded" and "textured", one VBO of cloth_mesh.hpp's triangles; either refilled
// from the ClothView each frame, with shaders that map world px into the letterboxed
// viewport. The backdrop is one textured quad under the cloth. Reads the snapshot only;
// owns nothing but its GL objects.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cloth_mesh.hpp"
#include "curtain/render/cloth_images.hpp"
#include "curtain/sim/cloth_view.hpp"
#include "framing.hpp"
#include "gl_api.hpp"
#include "style.hpp"

namespace curtain::render {

// The part of the world a box shows when it is not all of it (an output's world
// rectangle): its top-left, world px, and the whole world's size (0: the box shows it all).
struct WorldWindow {
  float x = 0.0f, y = 0.0f;
  float world_width = 0.0f, world_height = 0.0f;
};

class ClothRenderer {
 public:
  // Compiles the shader and creates the buffers; needs the context current. Returns
  // nullptr with `error` set when the shader does not build.
  static std::unique_ptr<ClothRenderer> create(const GlApi& gl, std::string& error);
  ~ClothRenderer();
  ClothRenderer(const ClothRenderer&) = delete;
  ClothRenderer& operator=(const ClothRenderer&) = delete;

  // Replaces the VBO's contents with the live links of `view`, or its triangles in the
  // shaded and textured styles (interpolated per `style`).
  void upload(const sim::ClothView& view, const Style& style);
  // Uploads the images as textures when they changed since the last call (their
  // generation); images the GL cannot take were refused before (max_texture_size()).
  void set_images(const ClothImages& images);
  // GL_MAX_TEXTURE_SIZE of this context, px.
  int max_texture_size() const { return max_texture_size_; }
  // Clears the whole framebuffer (bars included) to the background and draws the uploaded
  // links into the world box. Drawing again without an upload repeats the same frame,
  // which is how a screenshot is taken after the frame has been swapped away.
  // `px_per_point` scales the line width on high-density screens.
  void draw(const Letterbox& box, int framebuffer_w, int framebuffer_h, const Style& style, float px_per_point,
            const WorldWindow& window = {}) const;

  std::size_t uploaded_links() const { return vertex_count_ / 2; }
  std::size_t uploaded_triangles() const { return static_cast<std::size_t>(mesh_vertex_count_) / 3; }

 private:
  explicit ClothRenderer(const GlApi& gl) : gl_(gl) {}

  // One image's GL texture and the generation of the image it holds.
  struct Texture {
    GLuint name = 0;
    std::uint64_t generation = 0;
    bool present = false;
  };
  void upload_texture(Texture& texture, const ImageSlot& slot);
  // Fills the mesh program's uniforms for `style`; `texture` is 0 for the flat color.
  void use_mesh_program(const Style& style, GLuint texture, float world_w, float world_h, float origin_x = 0.0f,
                        float origin_y = 0.0f) const;

  const GlApi& gl_;
  GLuint program_ = 0;
  GLuint vertex_array_ = 0;
  GLuint vertex_buffer_ = 0;
  GLint world_size_uniform_ = -1;
  GLint world_origin_uniform_ = -1;
  GLint mesh_world_origin_uniform_ = -1;
  GLint color_uniform_ = -1;
  GLsizeiptr buffer_capacity_bytes_ = 0;
  GLsizei vertex_count_ = 0;
  float line_width_range_[2] = {1.0f, 1.0f};  // what glLineWidth accepts here
  std::vector<float> segments_;               // scratch, reused every frame

  // The triangles of "shaded" and "textured", and the backdrop's quad.
  GLuint mesh_program_ = 0;
  GLuint mesh_vertex_array_ = 0;
  GLuint mesh_vertex_buffer_ = 0;
  GLuint quad_vertex_array_ = 0;
  GLuint quad_vertex_buffer_ = 0;
  GLint mesh_world_size_uniform_ = -1;
  GLint mesh_use_texture_uniform_ = -1;
  GLint mesh_image_uniform_ = -1;
  GLint mesh_front_uniform_ = -1;
  GLint mesh_back_uniform_ = -1;
  GLint mesh_back_is_color_uniform_ = -1;
  GLint mesh_back_darkening_uniform_ = -1;
  GLsizeiptr mesh_capacity_bytes_ = 0;
  GLsizei mesh_vertex_count_ = 0;
  bool mesh_style_ = false;  // what the last upload filled: triangles (true) or lines
  ClothMesh mesh_;
  Texture cloth_texture_, backdrop_texture_;
  int max_texture_size_ = 0;
};

}  // namespace curtain::render
