#include "pneumarm/render/osmesa_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>

namespace pneumarm::render {
namespace {

// side of the default framebuffer [px]: MuJoCo renders into its own off-screen
// framebuffer object, so this one only has to exist
constexpr int kDefaultBufferSide = 16;

OSMesaContext Handle(void* context) { return static_cast<OSMesaContext>(context); }

}  // namespace

OsmesaContext::OsmesaContext()
    : pixels_(static_cast<std::size_t>(kDefaultBufferSide) * kDefaultBufferSide * 4) {
  const int attributes[] = {OSMESA_FORMAT,       OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,   24,
                            OSMESA_STENCIL_BITS, 8,
                            OSMESA_PROFILE,      OSMESA_COMPAT_PROFILE,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr) {
    throw std::runtime_error(
        "OSMesaCreateContextAttribs failed: cannot create an off-screen OpenGL context "
        "(is libosmesa6 installed?)");
  }
  MakeCurrent();
}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(Handle(context_));
}

void OsmesaContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == Handle(context_)) return;
  if (!OSMesaMakeCurrent(Handle(context_), pixels_.data(), GL_UNSIGNED_BYTE, kDefaultBufferSide,
                         kDefaultBufferSide)) {
    throw std::runtime_error("OSMesaMakeCurrent failed: cannot bind the off-screen context");
  }
}

std::string OsmesaContext::Renderer() {
  MakeCurrent();
  const auto* text = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return text != nullptr ? text : "";
}

}  // namespace pneumarm::render
