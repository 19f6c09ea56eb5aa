#include "sims/render/gl_api.h"

#include <stdexcept>
#include <string>

#include "sims/render/osmesa_library.h"

namespace skygraph::render {

namespace {

template <typename Fn>
void loadEntry(const OsmesaLibrary& osmesa, Fn*& slot, const char* name) {
  OSMESAproc proc = osmesa.GetProcAddress(name);
  if (proc == nullptr) {
    throw std::runtime_error(std::string("render: OSMesa does not provide ") + name);
  }
  slot = reinterpret_cast<Fn*>(proc);
}

}  // namespace

GlApi GlApi::load(const OsmesaLibrary& osmesa) {
  GlApi gl{};
#define SKYGRAPH_GL_ENTRY(name) loadEntry(osmesa, gl.name, "gl" #name)
  SKYGRAPH_GL_ENTRY(Begin);
  SKYGRAPH_GL_ENTRY(BindTexture);
  SKYGRAPH_GL_ENTRY(BlendFunc);
  SKYGRAPH_GL_ENTRY(Clear);
  SKYGRAPH_GL_ENTRY(ClearColor);
  SKYGRAPH_GL_ENTRY(ClearStencil);
  SKYGRAPH_GL_ENTRY(Color3f);
  SKYGRAPH_GL_ENTRY(Color4f);
  SKYGRAPH_GL_ENTRY(DeleteTextures);
  SKYGRAPH_GL_ENTRY(DepthFunc);
  SKYGRAPH_GL_ENTRY(DisableClientState);
  SKYGRAPH_GL_ENTRY(DrawElements);
  SKYGRAPH_GL_ENTRY(DepthMask);
  SKYGRAPH_GL_ENTRY(Disable);
  SKYGRAPH_GL_ENTRY(Enable);
  SKYGRAPH_GL_ENTRY(EnableClientState);
  SKYGRAPH_GL_ENTRY(End);
  SKYGRAPH_GL_ENTRY(Finish);
  SKYGRAPH_GL_ENTRY(Fogf);
  SKYGRAPH_GL_ENTRY(Fogfv);
  SKYGRAPH_GL_ENTRY(Fogi);
  SKYGRAPH_GL_ENTRY(Frustum);
  SKYGRAPH_GL_ENTRY(GenTextures);
  SKYGRAPH_GL_ENTRY(GetError);
  SKYGRAPH_GL_ENTRY(GetString);
  SKYGRAPH_GL_ENTRY(Hint);
  SKYGRAPH_GL_ENTRY(LightModelfv);
  SKYGRAPH_GL_ENTRY(LightModeli);
  SKYGRAPH_GL_ENTRY(Lightfv);
  SKYGRAPH_GL_ENTRY(LoadIdentity);
  SKYGRAPH_GL_ENTRY(LoadMatrixd);
  SKYGRAPH_GL_ENTRY(Materialf);
  SKYGRAPH_GL_ENTRY(Materialfv);
  SKYGRAPH_GL_ENTRY(MatrixMode);
  SKYGRAPH_GL_ENTRY(MultMatrixd);
  SKYGRAPH_GL_ENTRY(Normal3d);
  SKYGRAPH_GL_ENTRY(NormalPointer);
  SKYGRAPH_GL_ENTRY(PixelStorei);
  SKYGRAPH_GL_ENTRY(PopMatrix);
  SKYGRAPH_GL_ENTRY(PushMatrix);
  SKYGRAPH_GL_ENTRY(ReadPixels);
  SKYGRAPH_GL_ENTRY(ShadeModel);
  SKYGRAPH_GL_ENTRY(StencilFunc);
  SKYGRAPH_GL_ENTRY(StencilOp);
  SKYGRAPH_GL_ENTRY(TexCoord2d);
  SKYGRAPH_GL_ENTRY(TexEnvi);
  SKYGRAPH_GL_ENTRY(TexImage2D);
  SKYGRAPH_GL_ENTRY(TexParameterf);
  SKYGRAPH_GL_ENTRY(TexParameteri);
  SKYGRAPH_GL_ENTRY(Vertex2d);
  SKYGRAPH_GL_ENTRY(Vertex3d);
  SKYGRAPH_GL_ENTRY(VertexPointer);
  SKYGRAPH_GL_ENTRY(Viewport);
#undef SKYGRAPH_GL_ENTRY
  return gl;
}

}  // namespace skygraph::render
