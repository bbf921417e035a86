// The OpenGL 3.3 core functions the renderer calls, as a table of pointers filled once the
// context is current.
//
// Why a table rather than GL_GLEXT_PROTOTYPES + linking libOpenGL: the functions come from
// SDL_GL_GetProcAddress, so the binary has no link-time dependency on libGL/libOpenGL.
// `--headless` then starts on a machine with no GL libraries at all, and the same code
// runs under GLX (Xvfb, X11) and EGL (SDL's offscreen driver, KMS) without caring which
// library SDL loaded. The table is owned by the window (no global function pointers).
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace curtain::render {

struct GlApi {
  PFNGLGETERRORPROC GetError = nullptr;
  PFNGLGETINTEGERVPROC GetIntegerv = nullptr;
  PFNGLGETFLOATVPROC GetFloatv = nullptr;
  PFNGLGETSTRINGPROC GetString = nullptr;
  PFNGLGETSTRINGIPROC GetStringi = nullptr;
  PFNGLENABLEPROC Enable = nullptr;
  PFNGLDISABLEPROC Disable = nullptr;

  PFNGLVIEWPORTPROC Viewport = nullptr;
  PFNGLSCISSORPROC Scissor = nullptr;
  PFNGLCLEARCOLORPROC ClearColor = nullptr;
  PFNGLCLEARPROC Clear = nullptr;
  PFNGLLINEWIDTHPROC LineWidth = nullptr;
  PFNGLDRAWARRAYSPROC DrawArrays = nullptr;

  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer = nullptr;
  // Off-screen targets (an output's picture before its warp).
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers = nullptr;
  PFNGLFRAMEBUFFERTEXTURE2DPROC FramebufferTexture2D = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus = nullptr;
  PFNGLUNIFORM4FVPROC Uniform4fv = nullptr;
  PFNGLREADBUFFERPROC ReadBuffer = nullptr;
  PFNGLPIXELSTOREIPROC PixelStorei = nullptr;
  PFNGLREADPIXELSPROC ReadPixels = nullptr;

  PFNGLGENVERTEXARRAYSPROC GenVertexArrays = nullptr;
  PFNGLDELETEVERTEXARRAYSPROC DeleteVertexArrays = nullptr;
  PFNGLBINDVERTEXARRAYPROC BindVertexArray = nullptr;
  PFNGLGENBUFFERSPROC GenBuffers = nullptr;
  PFNGLDELETEBUFFERSPROC DeleteBuffers = nullptr;
  PFNGLBINDBUFFERPROC BindBuffer = nullptr;
  PFNGLBUFFERDATAPROC BufferData = nullptr;
  PFNGLBUFFERSUBDATAPROC BufferSubData = nullptr;
  PFNGLVERTEXATTRIBPOINTERPROC VertexAttribPointer = nullptr;
  PFNGLENABLEVERTEXATTRIBARRAYPROC EnableVertexAttribArray = nullptr;

  PFNGLCREATESHADERPROC CreateShader = nullptr;
  PFNGLDELETESHADERPROC DeleteShader = nullptr;
  PFNGLSHADERSOURCEPROC ShaderSource = nullptr;
  PFNGLCOMPILESHADERPROC CompileShader = nullptr;
  PFNGLGETSHADERIVPROC GetShaderiv = nullptr;
  PFNGLGETSHADERINFOLOGPROC GetShaderInfoLog = nullptr;
  PFNGLCREATEPROGRAMPROC CreateProgram = nullptr;
  PFNGLDELETEPROGRAMPROC DeleteProgram = nullptr;
  PFNGLATTACHSHADERPROC AttachShader = nullptr;
  PFNGLBINDATTRIBLOCATIONPROC BindAttribLocation = nullptr;
  PFNGLLINKPROGRAMPROC LinkProgram = nullptr;
  PFNGLGETPROGRAMIVPROC GetProgramiv = nullptr;
  PFNGLGETPROGRAMINFOLOGPROC GetProgramInfoLog = nullptr;
  PFNGLUSEPROGRAMPROC UseProgram = nullptr;
  PFNGLGETUNIFORMLOCATIONPROC GetUniformLocation = nullptr;
  PFNGLUNIFORM2FPROC Uniform2f = nullptr;
  PFNGLUNIFORM4FPROC Uniform4f = nullptr;
  PFNGLUNIFORM3FPROC Uniform3f = nullptr;
  PFNGLUNIFORM1IPROC Uniform1i = nullptr;
  PFNGLUNIFORM1FPROC Uniform1f = nullptr;

  // Textures (the "textured" style and the backdrop).
  PFNGLGENTEXTURESPROC GenTextures = nullptr;
  PFNGLDELETETEXTURESPROC DeleteTextures = nullptr;
  PFNGLBINDTEXTUREPROC BindTexture = nullptr;
  PFNGLACTIVETEXTUREPROC ActiveTexture = nullptr;
  PFNGLTEXIMAGE2DPROC TexImage2D = nullptr;
  PFNGLTEXPARAMETERIPROC TexParameteri = nullptr;

  // KHR_debug (core in 4.3): optional, null when the context lacks it.
  PFNGLDEBUGMESSAGECALLBACKPROC DebugMessageCallback = nullptr;
  PFNGLDEBUGMESSAGECONTROLPROC DebugMessageControl = nullptr;
};

using GlProcLoader = void* (*)(const char* name);

// Fills `gl` through `load`. Returns false with the first missing function in `error`.
// The optional KHR_debug entry points are loaded only when the context advertises them
// (a GLX loader returns non-null stubs even for functions the driver lacks).
bool load_gl_api(GlProcLoader load, GlApi& gl, std::string& error);

// Whether the current context offers `extension` (e.g. "GL_KHR_debug").
bool has_gl_extension(const GlApi& gl, const char* extension);

}  // namespace curtain::render
