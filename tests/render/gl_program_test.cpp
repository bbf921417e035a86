// The GL entry-point table and the program builder, in the context a real window makes
// current: every entry point is loaded, a missing one is named, and a shader that does
// not compile or link is refused with its stage and GL's log; the cloth's lines are drawn
// render.line_width wide.
#include <SDL.h>
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstring>

#include "gl_api.hpp"
#include "gl_program.hpp"
#include "tests/render/render_test_support.hpp"

namespace curtain::render {
namespace {

using namespace testing;

void* sdl_loader(const char* name) { return SDL_GL_GetProcAddress(name); }
void* without_clear(const char* name) { return std::strcmp(name, "glClear") == 0 ? nullptr : sdl_loader(name); }
void* without_clear_and_tex_parameter(const char* name) {
  return std::strcmp(name, "glTexParameteri") == 0 ? nullptr : without_clear(name);
}
void* without_tex_parameter(const char* name) {
  return std::strcmp(name, "glTexParameteri") == 0 ? nullptr : sdl_loader(name);
}

// The table is nothing but function pointers, so it can be read as an array of them.
constexpr std::size_t kEntryPoints = sizeof(GlApi) / sizeof(void*);
using EntryArray = std::array<void*, kEntryPoints>;
static_assert(sizeof(GlApi) == sizeof(EntryArray));

class GlTable : public ::testing::Test {
 protected:
  void SetUp() override {
    window_ = open_window(test_render_def(), 640.0f, 480.0f);  // its context is current
    ASSERT_NE(window_, nullptr);
  }
  std::unique_ptr<Window> window_;
};

TEST_F(GlTable, EveryEntryPointIsLoadedFromTheContext) {
  GlApi gl;
  std::string error = "left over";
  ASSERT_TRUE(load_gl_api(&sdl_loader, gl, error)) << error;
  EXPECT_EQ(error, "");
  const auto entries = std::bit_cast<EntryArray>(gl);
  for (std::size_t i = 0; i < kEntryPoints; ++i) EXPECT_NE(entries[i], nullptr) << "entry " << i << " of the table";
  // Mesa's contexts are 4.3 or later here, so KHR_debug is core and loaded too.
  EXPECT_NE(gl.DebugMessageCallback, nullptr);
  EXPECT_NE(gl.DebugMessageControl, nullptr);
}

TEST_F(GlTable, AMissingEntryPointIsRefusedByNameTheFirstOneMissing) {
  GlApi gl;
  std::string error;
  EXPECT_FALSE(load_gl_api(&without_clear, gl, error));
  EXPECT_EQ(error, "OpenGL function glClear is missing");
  EXPECT_FALSE(load_gl_api(&without_tex_parameter, gl, error));
  EXPECT_EQ(error, "OpenGL function glTexParameteri is missing") << "the last entry point is checked too";
  EXPECT_FALSE(load_gl_api(&without_clear_and_tex_parameter, gl, error));
  EXPECT_EQ(error, "OpenGL function glClear is missing") << "the first missing one";
}

// An extension is named whole: not by a prefix, nor one the context lacks; the last one
// the context lists is found, and looking reads no name past the list.
TEST_F(GlTable, AnExtensionIsFoundByItsWholeName) {
  GlApi gl;
  std::string error;
  ASSERT_TRUE(load_gl_api(&sdl_loader, gl, error)) << error;
  GLint count = 0;
  gl.GetIntegerv(GL_NUM_EXTENSIONS, &count);
  ASSERT_GT(count, 1);
  const std::string first = reinterpret_cast<const char*>(gl.GetStringi(GL_EXTENSIONS, 0));
  const std::string last = reinterpret_cast<const char*>(gl.GetStringi(GL_EXTENSIONS, static_cast<GLuint>(count - 1)));
  EXPECT_TRUE(has_gl_extension(gl, first.c_str()));
  EXPECT_TRUE(has_gl_extension(gl, last.c_str()));
  EXPECT_FALSE(has_gl_extension(gl, last.substr(0, last.size() - 1).c_str())) << "a prefix of " << last;
  EXPECT_FALSE(has_gl_extension(gl, "GL_CURTAIN_no_such_extension"));
  EXPECT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
}

constexpr const char* kVertex =
    "#version 330 core\n"
    "in vec2 position;\n"
    "in float weight;\n"
    "out vec2 carried;\n"
    "void main() { carried = position * weight; gl_Position = vec4(position, weight, 1.0); }\n";
constexpr const char* kFragment =
    "#version 330 core\n"
    "in vec2 carried;\n"
    "out vec4 color;\n"
    "void main() { color = vec4(carried, 0.0, 1.0); }\n";
constexpr const char* kBroken = "#version 330 core\nvoid main() { this is not glsl; }\n";
// Compiles, but reads `carried` as another type than the vertex shader writes: no link.
constexpr const char* kMismatchedFragment =
    "#version 330 core\n"
    "in vec3 carried;\n"
    "out vec4 color;\n"
    "void main() { color = vec4(carried, 1.0); }\n";

TEST_F(GlTable, AProgramLinksWithEachAttributeAtTheLocationItWasGiven) {
  GlApi gl;
  std::string error;
  ASSERT_TRUE(load_gl_api(&sdl_loader, gl, error)) << error;
  const GLuint program = link_program(gl, kVertex, kFragment, {{5, "position"}, {2, "weight"}}, "test ", error);
  ASSERT_NE(program, 0u) << error;
  const auto attribute_location = std::bit_cast<PFNGLGETATTRIBLOCATIONPROC>(sdl_loader("glGetAttribLocation"));
  ASSERT_NE(attribute_location, nullptr);
  EXPECT_EQ(attribute_location(program, "position"), 5);
  EXPECT_EQ(attribute_location(program, "weight"), 2);
  gl.DeleteProgram(program);
  EXPECT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// Which stage failed, after the caller's prefix, then GL's own log (never empty on Mesa).
void expect_refusal(const std::string& error, const std::string& prefix) {
  EXPECT_EQ(error.substr(0, prefix.size()), prefix) << error;
  EXPECT_GT(error.size(), prefix.size()) << "no compiler log after " << prefix;
}

TEST_F(GlTable, AShaderThatDoesNotCompileOrLinkIsRefusedWithItsStageAndLog) {
  GlApi gl;
  std::string error;
  ASSERT_TRUE(load_gl_api(&sdl_loader, gl, error)) << error;
  EXPECT_EQ(link_program(gl, kBroken, kFragment, {}, "output ", error), 0u);
  expect_refusal(error, "output vertex shader: ");
  error.clear();
  EXPECT_EQ(link_program(gl, kVertex, kBroken, {}, "output ", error), 0u);
  expect_refusal(error, "output fragment shader: ");
  error.clear();
  EXPECT_EQ(link_program(gl, kVertex, kMismatchedFragment, {}, "", error), 0u);
  expect_refusal(error, "shader link: ");
  EXPECT_EQ(gl.GetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// The cloth is the last thing drawn with lines (the overlays are ImGui's triangles), so the
// width it set is still the context's after the frame. Xvfb has 1 px per point.
TEST_F(GlTable, TheLinesAreDrawnRenderLineWidthWide) {
  const auto get_float = std::bit_cast<PFNGLGETFLOATVPROC>(sdl_loader("glGetFloatv"));
  ASSERT_NE(get_float, nullptr);
  const sim::ClothView view = torn_curtain_view();
  for (const float width : {1.0f, 2.5f, 4.0f}) {
    RenderDef def = test_render_def();
    def.line_width = width;
    window_->apply(def);
    ASSERT_TRUE(draw_and_capture(*window_, view, "line_width").has_value());
    GLfloat drawn = 0.0f;
    get_float(GL_LINE_WIDTH, &drawn);
    EXPECT_EQ(drawn, width);
  }
  EXPECT_EQ(window_->gl_errors(), 0u);
}

}  // namespace
}  // namespace curtain::render
