// PNG output and the process-wide headless renderer.
#include <stb_image_write.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "ovallab/render/osmesa_context.h"
#include "ovallab/render/renderer.h"

namespace ovallab::render {

void write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4)
    throw std::runtime_error("renderer: write_png(" + path + "): pixel buffer does not match " +
                             std::to_string(width) + "x" + std::to_string(height) + " RGBA8");
  // write beside the target, then rename: readers never see a truncated png
  const std::string tmp = path + ".tmp";
  if (!stbi_write_png(tmp.c_str(), width, height, 4, rgba.data(), width * 4)) {
    std::remove(tmp.c_str());
    throw std::runtime_error("renderer: cannot write " + tmp + " (missing directory or disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("renderer: cannot rename " + tmp + " to " + path);
  }
}

namespace {

// one context and renderer for the process: creating them costs far more than a frame
struct Headless {
  std::mutex mutex;
  std::unique_ptr<OsmesaContext> context;
  std::unique_ptr<Renderer> renderer;

  Renderer& at_size(int width, int height) {
    if (!context) {
      context = std::make_unique<OsmesaContext>(width, height);
      renderer = std::make_unique<Renderer>(OsmesaContext::loader());
    }
    context->resize(width, height);  // also makes it current on this thread
    return *renderer;
  }
};

Headless& headless() {
  // never destroyed: at exit mesa's own teardown may already have run, and destroying a context
  // after it crashes; the process exit frees everything anyway
  static Headless* h = new Headless;
  return *h;
}

}  // namespace

void render_frame_png(const Frame& frame, const RenderSettings& settings, int width, int height,
                      const std::string& path) {
  Headless& h = headless();
  std::lock_guard<std::mutex> lock(h.mutex);
  Renderer& r = h.at_size(width, height);
  r.draw(frame, settings, width, height);
  write_png(path, width, height, h.context->read_pixels());
}

void render_chart_png(const std::vector<ChartPanel>& panels, int columns, int width, int height,
                      const std::string& path) {
  Headless& h = headless();
  std::lock_guard<std::mutex> lock(h.mutex);
  Renderer& r = h.at_size(width, height);
  r.draw_chart(panels, columns, width, height);
  write_png(path, width, height, h.context->read_pixels());
}

void render_figure_png(const std::vector<RunSeries>& runs, FigureKind kind, int width, int height,
                       const std::string& path) {
  Headless& h = headless();
  std::lock_guard<std::mutex> lock(h.mutex);
  Renderer& r = h.at_size(width, height);
  r.draw_figure(runs, kind, width, height);
  write_png(path, width, height, h.context->read_pixels());
}

void render_roses_png(const std::vector<RoseView>& roses, int columns, const std::string& title, int width, int height,
                      const std::string& path) {
  Headless& h = headless();
  std::lock_guard<std::mutex> lock(h.mutex);
  Renderer& r = h.at_size(width, height);
  r.draw_roses(roses, columns, title, width, height);
  write_png(path, width, height, h.context->read_pixels());
}

}  // namespace ovallab::render
