// A GL driver whose contexts say they are OpenGL 3.2, for the test that the window refuses
// one under 3.3 (no_display_test.cpp). SDL loads it in place of libGL when
// SDL_OPENGL_LIBRARY names it: every GLX function is glvnd's libGLX (this library's
// dependency), and only the version the context reports is changed.
#include <GL/glcorearb.h>
#include <dlfcn.h>

#include <cstring>

namespace {

using GetProc = void (*(*)(const GLubyte*))();
using GetIntegerv = void (*)(GLenum, GLint*);
using GetString = const GLubyte* (*)(GLenum);

GetProc real_get_proc() { return reinterpret_cast<GetProc>(dlsym(RTLD_NEXT, "glXGetProcAddressARB")); }

template <typename F>
F real(const char* name) {
  return reinterpret_cast<F>(real_get_proc()(reinterpret_cast<const GLubyte*>(name)));
}

void get_integerv_at_3_2(GLenum name, GLint* value) {
  real<GetIntegerv>("glGetIntegerv")(name, value);
  if (name == GL_MAJOR_VERSION) *value = 3;
  if (name == GL_MINOR_VERSION) *value = 2;
}

const GLubyte* get_string_at_3_2(GLenum name) {
  if (name == GL_VERSION) return reinterpret_cast<const GLubyte*>("3.2 (curtain's test driver)");
  return real<GetString>("glGetString")(name);
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void (*glXGetProcAddressARB(const GLubyte* name))() {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strcmp(n, "glGetIntegerv") == 0) return reinterpret_cast<void (*)()>(&get_integerv_at_3_2);
  if (std::strcmp(n, "glGetString") == 0) return reinterpret_cast<void (*)()>(&get_string_at_3_2);
  return real_get_proc()(name);
}

extern "C" __attribute__((visibility("default"))) void (*glXGetProcAddress(const GLubyte* name))() {
  return glXGetProcAddressARB(name);
}
