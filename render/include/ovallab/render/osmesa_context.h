// A headless OpenGL 3.3 core context on an offscreen RGBA8 buffer (OSMesa, llvmpipe).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ovallab/render/gl_loader.h"

namespace ovallab::render {

// Creates an OSMesa OpenGL 3.3 core-profile context of width x height pixels and makes it current
// on the calling thread. Throws std::runtime_error when OSMesa cannot create it.
class OsmesaContext {
 public:
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Reallocates the offscreen buffer (no-op when the size is unchanged) and makes it current.
  void resize(int width, int height);
  // Binds the context and its buffer to the calling thread.
  void make_current();
  // Waits for the GL and returns the offscreen buffer, top-row-first RGBA8. Same pixels as
  // Renderer::read_pixels but a plain copy, without glReadPixels' slow path in llvmpipe.
  std::vector<std::uint8_t> read_pixels();
  int width() const;
  int height() const;

  // OSMesaGetProcAddress, for Renderer's constructor.
  static GlLoader loader();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ovallab::render
