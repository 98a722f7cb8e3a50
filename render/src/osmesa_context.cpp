#include "ovallab/render/osmesa_context.h"

#include <GL/osmesa.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace ovallab::render {

struct OsmesaContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA8, owned here; OSMesa draws into it
  int width = 0, height = 0;
};

OsmesaContext::OsmesaContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  // core profile 3.3 with no depth or stencil: the renderer is 2D and blends in paint order
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,
                         OSMESA_DEPTH_BITS, 0,
                         OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->context == nullptr)
    throw std::runtime_error("renderer: OSMesa could not create an OpenGL 3.3 core context "
                             "(needs Mesa >= 12 with the gallium OSMesa front end)");
  resize(width, height);
}

OsmesaContext::~OsmesaContext() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

void OsmesaContext::resize(int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error("renderer: OSMesa buffer size must be positive, got " +
                             std::to_string(width) + "x" + std::to_string(height));
  if (width != impl_->width || height != impl_->height) {
    impl_->buffer.assign(static_cast<size_t>(width) * height * 4, 0);
    impl_->width = width;
    impl_->height = height;
  }
  make_current();
}

void OsmesaContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width,
                         impl_->height))
    throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  // row 0 of our buffer is the top row, as in image files
  OSMesaPixelStore(OSMESA_Y_UP, 0);
}

std::vector<std::uint8_t> OsmesaContext::read_pixels() {
  // osmesa copies the rendered image into the buffer when the gl finishes
  glFinish();
  return std::vector<std::uint8_t>(impl_->buffer.begin(), impl_->buffer.end());
}

int OsmesaContext::width() const { return impl_->width; }
int OsmesaContext::height() const { return impl_->height; }

GlLoader OsmesaContext::loader() { return &OSMesaGetProcAddress; }

}  // namespace ovallab::render
