#pragma once

#include <GL/gl.h>

namespace skygraph::render {

struct OsmesaLibrary;

// Every GL entry point the renderer uses, fetched from OSMesa at run time. In the Qt app
// process libOpenGL is also loaded and its gl* symbols would win the dynamic link, sending
// calls to a dispatch table that has no OSMesa context; calling through these pointers
// guarantees they reach OSMesa. Members are named after the gl functions without "gl".
struct GlApi {
  void(GLAPIENTRY* Begin)(GLenum);
  void(GLAPIENTRY* BindTexture)(GLenum, GLuint);
  void(GLAPIENTRY* BlendFunc)(GLenum, GLenum);
  void(GLAPIENTRY* Clear)(GLbitfield);
  void(GLAPIENTRY* ClearColor)(GLclampf, GLclampf, GLclampf, GLclampf);
  void(GLAPIENTRY* ClearStencil)(GLint);
  void(GLAPIENTRY* Color3f)(GLfloat, GLfloat, GLfloat);
  void(GLAPIENTRY* Color4f)(GLfloat, GLfloat, GLfloat, GLfloat);
  void(GLAPIENTRY* DeleteTextures)(GLsizei, const GLuint*);
  void(GLAPIENTRY* DepthFunc)(GLenum);
  void(GLAPIENTRY* DisableClientState)(GLenum);
  void(GLAPIENTRY* DrawElements)(GLenum, GLsizei, GLenum, const GLvoid*);
  void(GLAPIENTRY* DepthMask)(GLboolean);
  void(GLAPIENTRY* Disable)(GLenum);
  void(GLAPIENTRY* Enable)(GLenum);
  void(GLAPIENTRY* EnableClientState)(GLenum);
  void(GLAPIENTRY* End)();
  void(GLAPIENTRY* Finish)();
  void(GLAPIENTRY* Fogf)(GLenum, GLfloat);
  void(GLAPIENTRY* Fogfv)(GLenum, const GLfloat*);
  void(GLAPIENTRY* Fogi)(GLenum, GLint);
  void(GLAPIENTRY* Frustum)(GLdouble, GLdouble, GLdouble, GLdouble, GLdouble, GLdouble);
  void(GLAPIENTRY* GenTextures)(GLsizei, GLuint*);
  GLenum(GLAPIENTRY* GetError)();
  const GLubyte*(GLAPIENTRY* GetString)(GLenum);
  void(GLAPIENTRY* Hint)(GLenum, GLenum);
  void(GLAPIENTRY* LightModelfv)(GLenum, const GLfloat*);
  void(GLAPIENTRY* LightModeli)(GLenum, GLint);
  void(GLAPIENTRY* Lightfv)(GLenum, GLenum, const GLfloat*);
  void(GLAPIENTRY* LoadIdentity)();
  void(GLAPIENTRY* LoadMatrixd)(const GLdouble*);
  void(GLAPIENTRY* Materialf)(GLenum, GLenum, GLfloat);
  void(GLAPIENTRY* Materialfv)(GLenum, GLenum, const GLfloat*);
  void(GLAPIENTRY* MatrixMode)(GLenum);
  void(GLAPIENTRY* MultMatrixd)(const GLdouble*);
  void(GLAPIENTRY* Normal3d)(GLdouble, GLdouble, GLdouble);
  void(GLAPIENTRY* NormalPointer)(GLenum, GLsizei, const GLvoid*);
  void(GLAPIENTRY* PixelStorei)(GLenum, GLint);
  void(GLAPIENTRY* PopMatrix)();
  void(GLAPIENTRY* PushMatrix)();
  void(GLAPIENTRY* ReadPixels)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, GLvoid*);
  void(GLAPIENTRY* ShadeModel)(GLenum);
  void(GLAPIENTRY* StencilFunc)(GLenum, GLint, GLuint);
  void(GLAPIENTRY* StencilOp)(GLenum, GLenum, GLenum);
  void(GLAPIENTRY* TexCoord2d)(GLdouble, GLdouble);
  void(GLAPIENTRY* TexEnvi)(GLenum, GLenum, GLint);
  void(GLAPIENTRY* TexImage2D)(GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum,
                               const GLvoid*);
  void(GLAPIENTRY* TexParameterf)(GLenum, GLenum, GLfloat);
  void(GLAPIENTRY* TexParameteri)(GLenum, GLenum, GLint);
  void(GLAPIENTRY* Vertex2d)(GLdouble, GLdouble);
  void(GLAPIENTRY* Vertex3d)(GLdouble, GLdouble, GLdouble);
  void(GLAPIENTRY* VertexPointer)(GLint, GLenum, GLsizei, const GLvoid*);
  void(GLAPIENTRY* Viewport)(GLint, GLint, GLsizei, GLsizei);

  // Throws std::runtime_error naming the first entry point OSMesa does not provide.
  static GlApi load(const OsmesaLibrary& osmesa);
};

}  // namespace skygraph::render
