#include "rose.h"

#include <algorithm>
#include <cmath>

namespace ovallab::render::detail {
namespace {

constexpr float kPi = 3.14159265f;

// the point at radius r (in rose units) and direction t (rad, counter-clockwise from x)
Point polar(Point c, float scale, double r, double t) {
  return {c.x + scale * static_cast<float>(r * std::cos(t)), c.y - scale * static_cast<float>(r * std::sin(t))};
}

void dashed_polyline(Canvas& canvas, const std::vector<Point>& p, float width, float dash, Rgba colour) {
  float along = 0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    const float len = std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
    if (std::fmod(along, 2 * dash) < dash) canvas.line(p[k - 1], p[k], width, colour);
    along += len;
  }
}

}  // namespace

void draw_rose(Canvas& canvas, const PixelRect& box, const RoseView& rose, float fs) {
  const Rgba ink = grey(30), petal = to_rgba(run_colour(0), 150), rim = to_rgba(run_colour(0)),
             outline = to_rgba(run_colour(1)), fit = grey(20);
  canvas.text(rose.title, box.x + 0.5f * box.w, box.y + 0.2f * fs, fs, ink, Align::Centre, Align::Start, false, true);
  const float legend_h = 2.6f * fs;
  const float top = box.y + 1.6f * fs, bottom = box.y + box.h - legend_h;
  const float radius = std::max(4.0f, 0.5f * std::min<float>(box.w - 2.0f * fs, bottom - top) - 0.9f * fs);
  const Point c{box.x + 0.5f * box.w, 0.5f * (top + bottom)};
  // the largest radius drawn sets the scale, so every rose fills its box
  const std::size_t n = rose.filled.size();
  double r_max = 1.0;
  for (double v : rose.filled) r_max = std::max(r_max, v);
  for (double v : rose.outline) r_max = std::max(r_max, v);
  if (rose.fit_a > 0) r_max = std::max(r_max, 1.0 + rose.fit_a);
  const float scale = radius / static_cast<float>(r_max);
  // rings at 0.5, 1 (isotropic), 1.5, ... and the axes
  for (double ring = 0.5; ring <= r_max + 1e-9; ring += 0.5) {
    std::vector<Point> p;
    for (int k = 0; k <= 96; ++k) p.push_back(polar(c, scale, ring, 2 * kPi * k / 96));
    canvas.polyline(p, ring == 1.0 ? 1.4f : 0.8f, grey(ring == 1.0 ? 150 : 205));
  }
  canvas.line({c.x - radius - 0.3f * fs, c.y}, {c.x + radius + 0.3f * fs, c.y}, 0.8f, grey(190));
  canvas.line({c.x, c.y - radius - 0.3f * fs}, {c.x, c.y + radius + 0.3f * fs}, 0.8f, grey(190));
  canvas.text("x", c.x + radius + 0.45f * fs, c.y, 0.8f * fs, grey(90), Align::Start, Align::Centre, false, true);
  canvas.text("y", c.x, c.y - radius - 0.35f * fs, 0.8f * fs, grey(90), Align::Centre, Align::End, false, true);
  if (n == 0) {
    canvas.text("(none)", c.x, c.y, fs, grey(90), Align::Centre, Align::Centre, false, true);
    return;
  }
  // petals over the full turn: bin k covers [k, k + 1) * 180/n deg and its reverse
  const double w = kPi / static_cast<double>(n);
  for (int half = 0; half < 2; ++half)
    for (std::size_t k = 0; k < n; ++k) {
      const double t0 = half * kPi + k * w, t1 = t0 + w, r = rose.filled[k];
      if (r <= 0) continue;
      const Point a = polar(c, scale, r, t0), b = polar(c, scale, r, t1);
      canvas.triangle(c, a, b, petal);
      canvas.line(a, b, 1.2f, rim);
    }
  // the second quantity, through the bin centres
  if (!rose.outline.empty()) {
    std::vector<Point> p;
    for (int half = 0; half < 2; ++half)
      for (std::size_t k = 0; k < rose.outline.size(); ++k)
        p.push_back(polar(c, scale, rose.outline[k], half * kPi + (k + 0.5) * kPi / rose.outline.size()));
    p.push_back(p.front());
    canvas.polyline(p, std::max(1.8f, 0.14f * fs), outline);
  }
  // the fit 1 + a cos 2 (t - theta)
  if (rose.fit_a > 0) {
    std::vector<Point> p;
    const double th = rose.fit_theta_deg * kPi / 180.0;
    for (int k = 0; k <= 180; ++k) {
      const double t = 2 * kPi * k / 180;
      p.push_back(polar(c, scale, std::max(0.0, 1.0 + rose.fit_a * std::cos(2 * (t - th))), t));
    }
    dashed_polyline(canvas, p, 1.3f, 0.45f * fs, fit);
  }
  // legend and note
  float y = bottom + 0.35f * fs;
  const float lfs = 0.78f * fs;
  float x = box.x + 0.5f * fs;
  const auto key = [&](Rgba colour, const std::string& label, bool dash) {
    if (label.empty()) return;
    if (dash) {
      canvas.line({x, y + 0.5f * lfs}, {x + 0.5f * fs, y + 0.5f * lfs}, 1.3f, colour);
      canvas.line({x + 0.8f * fs, y + 0.5f * lfs}, {x + 1.3f * fs, y + 0.5f * lfs}, 1.3f, colour);
    } else {
      canvas.rect(x, y + 0.1f * lfs, 1.3f * fs, 0.8f * lfs, colour);
    }
    x += 1.6f * fs;
    x += canvas.text(label, x, y, lfs, ink, Align::Start, Align::Start, false, true) + 0.9f * fs;
  };
  key(petal, rose.filled_label, false);
  key(outline, rose.outline_label, false);
  if (rose.fit_a > 0) key(fit, "fit", true);
  if (!rose.note.empty())
    canvas.text(rose.note, box.x + 0.5f * box.w, y + 1.2f * lfs, lfs, grey(60), Align::Centre, Align::Start, false, true);
}

void draw_rose_grid(Canvas& canvas, const std::vector<RoseView>& roses, int columns, const std::string& title, int width,
                    int height) {
  if (roses.empty()) return;
  const int cols = std::max(1, std::min<int>(columns, static_cast<int>(roses.size())));
  const int rows = (static_cast<int>(roses.size()) + cols - 1) / cols;
  const float m = 0.015f * std::min(width, height);
  // the title fits the width: about half a font size a character
  const float head = title.empty() ? 0.0f
                                   : std::clamp(std::min(height / 30.0f, 1.8f * width / std::max<float>(20, title.size())), 10.0f, 40.0f);
  const int cw = static_cast<int>((width - 2 * m) / cols), ch = static_cast<int>((height - 2 * m - 1.6f * head) / rows);
  const float fs = std::clamp(std::min(cw, ch) / 22.0f, 9.0f, 30.0f);
  if (!title.empty())
    canvas.text(title, 0.5f * width, m, head, grey(20), Align::Centre, Align::Start, false, true);
  for (std::size_t k = 0; k < roses.size(); ++k) {
    const PixelRect box{int(m) + static_cast<int>(k % cols) * cw, int(m + 1.6f * head) + static_cast<int>(k / cols) * ch, cw, ch};
    draw_rose(canvas, box, roses[k], fs);
  }
}

}  // namespace ovallab::render::detail
