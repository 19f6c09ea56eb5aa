// OSMesa, opened with dlopen when the first Renderer is made. Linked, it would load OSMesa and
// LLVM into every process that merely could draw: 70 ms of start-up for `skygraph-run validate`.
#pragma once

#include <GL/osmesa.h>

#include <string>

namespace skygraph::render {

// The OSMesa entry points the renderer calls; every gl* one goes through GetProcAddress (see
// gl_api.h). Members are named after the OSMesa functions without "OSMesa".
struct OsmesaLibrary {
  OSMesaContext(GLAPIENTRY* CreateContextExt)(GLenum, GLint, GLint, GLint, OSMesaContext);
  GLboolean(GLAPIENTRY* MakeCurrent)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  void(GLAPIENTRY* DestroyContext)(OSMesaContext);
  OSMESAproc(GLAPIENTRY* GetProcAddress)(const char*);

  // Opened once per process and never closed (LLVM does not unload cleanly). Throws
  // std::runtime_error naming the file and the loader's reason when it cannot be opened; a later
  // call tries again.
  static const OsmesaLibrary& get();
};

// The file get() opens: $SKYGRAPH_OSMESA when set (another Mesa build), else the soname a link
// against OSMesa would have recorded, found at build time.
std::string osmesaFile();

}  // namespace skygraph::render
