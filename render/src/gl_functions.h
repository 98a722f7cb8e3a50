// The OpenGL 3.3 core functions the renderer uses, loaded through a get-proc-address callback.
//
// No GLEW: it assumes a window-system context and is fragile with OSMesa. The table is a plain
// struct of function pointers, one per entry of the X-macro list below.
#pragma once

#include <GL/glcorearb.h>

#include <string>

#include "ovallab/render/gl_loader.h"

namespace ovallab::render::detail {

#define OVALLAB_GL_FUNCTIONS(X)                                  \
  X(PFNGLGETERRORPROC, GetError)                                 \
  X(PFNGLGETSTRINGPROC, GetString)                               \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                           \
  X(PFNGLVIEWPORTPROC, Viewport)                                 \
  X(PFNGLSCISSORPROC, Scissor)                                   \
  X(PFNGLENABLEPROC, Enable)                                     \
  X(PFNGLDISABLEPROC, Disable)                                   \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)               \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation)                       \
  X(PFNGLCLEARCOLORPROC, ClearColor)                             \
  X(PFNGLCLEARPROC, Clear)                                       \
  X(PFNGLCOLORMASKPROC, ColorMask)                               \
  X(PFNGLREADPIXELSPROC, ReadPixels)                             \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                             \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                           \
  X(PFNGLFINISHPROC, Finish)                                     \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                   \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)             \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                   \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                             \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                       \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                             \
  X(PFNGLBUFFERDATAPROC, BufferData)                             \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                       \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)           \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)   \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)           \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                             \
  X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)           \
  X(PFNGLCREATESHADERPROC, CreateShader)                         \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                         \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                       \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                           \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                 \
  X(PFNGLDELETESHADERPROC, DeleteShader)                         \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                       \
  X(PFNGLATTACHSHADERPROC, AttachShader)                         \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)             \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                           \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                         \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)               \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                       \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                             \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)             \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                               \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                               \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                               \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                               \
  X(PFNGLGENTEXTURESPROC, GenTextures)                           \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                     \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                           \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                       \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                             \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)

struct Gl {
#define OVALLAB_GL_MEMBER(type, name) type name = nullptr;
  OVALLAB_GL_FUNCTIONS(OVALLAB_GL_MEMBER)
#undef OVALLAB_GL_MEMBER

  // fills every entry; throws std::runtime_error naming the first missing function
  void load(GlLoader get_proc);
  // "" or the first pending error with where it was seen; drains the error queue
  std::string error(const char* where) const;
  // throws std::runtime_error when an error is pending (debug helper used after each layer)
  void check(const char* where) const;
};

}  // namespace ovallab::render::detail
