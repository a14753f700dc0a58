#pragma once
// Our OpenGL 3.3 core function loader. Nothing in gui/ links libGL: every GL entry point is a
// pointer resolved at run time through the current context's getProcAddress (GLFW's or OSMesa's),
// so the same renderer runs in a window and offscreen. Debian's prebuilt ImGui OpenGL3 backend
// loads libGL itself and aborts under OSMesa, which is why its source is compiled here against
// this header instead (IMGUI_IMPL_OPENGL_LOADER_CUSTOM).
#include <GL/glcorearb.h>

#include <string>

// X-macro list: (return type, name, argument list) of every GL function gui/ and the ImGui
// backend call.
#define MAPSTATION_GL_FUNCTIONS(X)                                                            \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                                                  \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                                                    \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                                                        \
  X(PFNGLBINDSAMPLERPROC, glBindSampler)                                                      \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                                                      \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                                              \
  X(PFNGLBLENDEQUATIONPROC, glBlendEquation)                                                  \
  X(PFNGLBLENDEQUATIONSEPARATEPROC, glBlendEquationSeparate)                                  \
  X(PFNGLBLENDFUNCPROC, glBlendFunc)                                                          \
  X(PFNGLBLENDFUNCSEPARATEPROC, glBlendFuncSeparate)                                          \
  X(PFNGLBUFFERDATAPROC, glBufferData)                                                        \
  X(PFNGLBUFFERSUBDATAPROC, glBufferSubData)                                                  \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                                                  \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                                                  \
  X(PFNGLCREATESHADERPROC, glCreateShader)                                                    \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                                                  \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                                                  \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                                                    \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                                                \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)                                        \
  X(PFNGLDETACHSHADERPROC, glDetachShader)                                                    \
  X(PFNGLDISABLEPROC, glDisable)                                                              \
  X(PFNGLDRAWELEMENTSPROC, glDrawElements)                                                    \
  X(PFNGLDRAWELEMENTSBASEVERTEXPROC, glDrawElementsBaseVertex)                                \
  X(PFNGLENABLEPROC, glEnable)                                                                \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)                              \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                                                        \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                                                      \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                                              \
  X(PFNGLGETATTRIBLOCATIONPROC, glGetAttribLocation)                                          \
  X(PFNGLGETINTEGERVPROC, glGetIntegerv)                                                      \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                                          \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                                    \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                                            \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                                                      \
  X(PFNGLGETSTRINGPROC, glGetString)                                                          \
  X(PFNGLGETSTRINGIPROC, glGetStringi)                                                        \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                                        \
  X(PFNGLISENABLEDPROC, glIsEnabled)                                                          \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                                                      \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                                                      \
  X(PFNGLPOLYGONMODEPROC, glPolygonMode)                                                      \
  X(PFNGLSCISSORPROC, glScissor)                                                              \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                                                    \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                                                        \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                                                  \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                                                          \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                                                          \
  X(PFNGLUNIFORM2FPROC, glUniform2f)                                                          \
  X(PFNGLUNIFORM4FPROC, glUniform4f)                                                          \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                                            \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                                                        \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)                                      \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, glVertexAttribIPointer)                                    \
  X(PFNGLVIEWPORTPROC, glViewport)                                                            \
  X(PFNGLCLEARPROC, glClear)                                                                  \
  X(PFNGLCLEARCOLORPROC, glClearColor)                                                        \
  X(PFNGLCLEARBUFFERIVPROC, glClearBufferiv)                                                  \
  X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv)                                                  \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                                                        \
  X(PFNGLREADPIXELSPROC, glReadPixels)                                                        \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                                                        \
  X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                                                      \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                                              \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                                              \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)                                        \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)                                    \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)                              \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                                            \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)                                            \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)                                      \
  X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)                                      \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)                                \
  X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer)                                              \
  X(PFNGLDEPTHFUNCPROC, glDepthFunc)                                                          \
  X(PFNGLDEPTHMASKPROC, glDepthMask)                                                          \
  X(PFNGLLINEWIDTHPROC, glLineWidth)                                                          \
  X(PFNGLFINISHPROC, glFinish)                                                                \
  X(PFNGLGETERRORPROC, glGetError)

#define MAPSTATION_GL_DECLARE(type, name) extern type mapstation_##name;
MAPSTATION_GL_FUNCTIONS(MAPSTATION_GL_DECLARE)
#undef MAPSTATION_GL_DECLARE

// The GL names used by our code and the ImGui backend map onto the pointers.
#define glActiveTexture mapstation_glActiveTexture
#define glAttachShader mapstation_glAttachShader
#define glBindBuffer mapstation_glBindBuffer
#define glBindSampler mapstation_glBindSampler
#define glBindTexture mapstation_glBindTexture
#define glBindVertexArray mapstation_glBindVertexArray
#define glBlendEquation mapstation_glBlendEquation
#define glBlendEquationSeparate mapstation_glBlendEquationSeparate
#define glBlendFunc mapstation_glBlendFunc
#define glBlendFuncSeparate mapstation_glBlendFuncSeparate
#define glBufferData mapstation_glBufferData
#define glBufferSubData mapstation_glBufferSubData
#define glCompileShader mapstation_glCompileShader
#define glCreateProgram mapstation_glCreateProgram
#define glCreateShader mapstation_glCreateShader
#define glDeleteBuffers mapstation_glDeleteBuffers
#define glDeleteProgram mapstation_glDeleteProgram
#define glDeleteShader mapstation_glDeleteShader
#define glDeleteTextures mapstation_glDeleteTextures
#define glDeleteVertexArrays mapstation_glDeleteVertexArrays
#define glDetachShader mapstation_glDetachShader
#define glDisable mapstation_glDisable
#define glDrawElements mapstation_glDrawElements
#define glDrawElementsBaseVertex mapstation_glDrawElementsBaseVertex
#define glEnable mapstation_glEnable
#define glEnableVertexAttribArray mapstation_glEnableVertexAttribArray
#define glGenBuffers mapstation_glGenBuffers
#define glGenTextures mapstation_glGenTextures
#define glGenVertexArrays mapstation_glGenVertexArrays
#define glGetAttribLocation mapstation_glGetAttribLocation
#define glGetIntegerv mapstation_glGetIntegerv
#define glGetProgramInfoLog mapstation_glGetProgramInfoLog
#define glGetProgramiv mapstation_glGetProgramiv
#define glGetShaderInfoLog mapstation_glGetShaderInfoLog
#define glGetShaderiv mapstation_glGetShaderiv
#define glGetString mapstation_glGetString
#define glGetStringi mapstation_glGetStringi
#define glGetUniformLocation mapstation_glGetUniformLocation
#define glIsEnabled mapstation_glIsEnabled
#define glLinkProgram mapstation_glLinkProgram
#define glPixelStorei mapstation_glPixelStorei
#define glPolygonMode mapstation_glPolygonMode
#define glScissor mapstation_glScissor
#define glShaderSource mapstation_glShaderSource
#define glTexImage2D mapstation_glTexImage2D
#define glTexParameteri mapstation_glTexParameteri
#define glUniform1i mapstation_glUniform1i
#define glUniform1f mapstation_glUniform1f
#define glUniform2f mapstation_glUniform2f
#define glUniform4f mapstation_glUniform4f
#define glUniformMatrix4fv mapstation_glUniformMatrix4fv
#define glUseProgram mapstation_glUseProgram
#define glVertexAttribPointer mapstation_glVertexAttribPointer
#define glVertexAttribIPointer mapstation_glVertexAttribIPointer
#define glViewport mapstation_glViewport
#define glClear mapstation_glClear
#define glClearColor mapstation_glClearColor
#define glClearBufferiv mapstation_glClearBufferiv
#define glClearBufferfv mapstation_glClearBufferfv
#define glDrawArrays mapstation_glDrawArrays
#define glReadPixels mapstation_glReadPixels
#define glReadBuffer mapstation_glReadBuffer
#define glDrawBuffers mapstation_glDrawBuffers
#define glGenFramebuffers mapstation_glGenFramebuffers
#define glBindFramebuffer mapstation_glBindFramebuffer
#define glDeleteFramebuffers mapstation_glDeleteFramebuffers
#define glFramebufferTexture2D mapstation_glFramebufferTexture2D
#define glFramebufferRenderbuffer mapstation_glFramebufferRenderbuffer
#define glGenRenderbuffers mapstation_glGenRenderbuffers
#define glBindRenderbuffer mapstation_glBindRenderbuffer
#define glDeleteRenderbuffers mapstation_glDeleteRenderbuffers
#define glRenderbufferStorage mapstation_glRenderbufferStorage
#define glCheckFramebufferStatus mapstation_glCheckFramebufferStatus
#define glBlitFramebuffer mapstation_glBlitFramebuffer
#define glDepthFunc mapstation_glDepthFunc
#define glDepthMask mapstation_glDepthMask
#define glLineWidth mapstation_glLineWidth
#define glFinish mapstation_glFinish
#define glGetError mapstation_glGetError

namespace mapstation::gui {

using GlProcLoader = void* (*)(const char* name);

// Resolves every function of the list through `loader` (the context must be current). Returns
// "" on success, else the names that could not be resolved.
std::string loadGlFunctions(GlProcLoader loader);

}  // namespace mapstation::gui
