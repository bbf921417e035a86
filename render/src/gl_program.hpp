#pragma once
// One GL program from a vertex and a fragment shader's source, for every renderer.

#include <initializer_list>
#include <string>

#include "gl_api.hpp"

namespace curtain::render {

// An attribute bound to a fixed location before the link.
struct AttributeLocation {
  GLuint location;
  const char* name;
};

// The linked program, or 0 with `error` saying which stage failed and GL's log, prefixed
// by `what` ("output " for "output vertex shader: ..."). Nothing is left to delete on failure.
GLuint link_program(const GlApi& gl, const char* vertex_source, const char* fragment_source,
                    std::initializer_list<AttributeLocation> attributes, const std::string& what, std::string& error);

}  // namespace curtain::render
