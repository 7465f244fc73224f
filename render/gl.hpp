// OpenGL with the extension prototypes (buffer objects) that Mesa exports.
// Private to render/: no header outside this folder includes GL.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
