#include "sims/render/osmesa_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>

namespace skygraph::render {

namespace {

template <typename Fn>
void loadEntry(void* handle, const std::string& file, Fn*& slot, const char* name) {
  slot = reinterpret_cast<Fn*>(dlsym(handle, name));
  if (slot == nullptr) throw std::runtime_error("render: " + file + " does not provide " + name);
}

OsmesaLibrary open() {
  const std::string file = osmesaFile();
  // RTLD_LOCAL: OSMesa's gl* symbols stay out of the global scope, where the Qt app's libOpenGL
  // has its own.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error("render: cannot load OSMesa from " + file + " (" +
                             (why ? why : "unknown reason") +
                             "); install it (Debian: libosmesa6) or set SKYGRAPH_OSMESA to its "
                             "file");
  }
  // A file without these is left open too: closing would run LLVM's exit code early.
  OsmesaLibrary lib{};
  loadEntry(handle, file, lib.CreateContextExt, "OSMesaCreateContextExt");
  loadEntry(handle, file, lib.MakeCurrent, "OSMesaMakeCurrent");
  loadEntry(handle, file, lib.DestroyContext, "OSMesaDestroyContext");
  loadEntry(handle, file, lib.GetProcAddress, "OSMesaGetProcAddress");
  return lib;
}

}  // namespace

const OsmesaLibrary& OsmesaLibrary::get() {
  static const OsmesaLibrary lib = open();
  return lib;
}

std::string osmesaFile() {
  const char* chosen = std::getenv("SKYGRAPH_OSMESA");
  return chosen != nullptr && *chosen != '\0' ? chosen : SKYGRAPH_OSMESA_SONAME;
}

}  // namespace skygraph::render
