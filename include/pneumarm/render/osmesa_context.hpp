#pragma once
// A headless OpenGL context: Mesa's off-screen renderer (OSMesa, llvmpipe in
// software), made current on the calling thread. MuJoCo's GL loader finds its
// functions through OSMesaGetProcAddress, which this library puts in the global
// symbol table by linking libOSMesa directly (docs/render.md).

#include <string>
#include <vector>

namespace pneumarm::render {

// one OSMesa context with its own small default framebuffer; not copyable
class OsmesaContext {
 public:
  // creates a compatibility-profile RGBA context (24-bit depth, 8-bit stencil) and
  // makes it current; throws std::runtime_error naming what failed
  OsmesaContext();
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // makes this context current on the calling thread; throws std::runtime_error
  void MakeCurrent();

  // the GL_RENDERER string of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string Renderer();

 private:
  void* context_ = nullptr;           // OSMesaContext
  std::vector<unsigned char> pixels_;  // the default framebuffer (MuJoCo draws off-screen)
};

}  // namespace pneumarm::render
