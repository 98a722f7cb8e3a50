#include "plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace ovallab::render::detail {

PixelRect plot_frame(const PixelRect& outer, float font_px) {
  // left: rotated axis label + tick labels; bottom: tick labels + axis label
  const int left = static_cast<int>(std::lround(font_px * 4.6f));
  const int bottom = static_cast<int>(std::lround(font_px * 3.0f));
  const int top = static_cast<int>(std::lround(font_px * 0.9f));
  const int right = static_cast<int>(std::lround(font_px * 0.9f));
  return {outer.x + left, outer.y + top, std::max(1, outer.w - left - right), std::max(1, outer.h - top - bottom)};
}

std::vector<double> nice_ticks(double lo, double hi, int target, int* decimals) {
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double m = f < 1.5 ? 1.0 : f < 2.25 ? 2.0 : f < 3.5 ? 2.5 : f < 7.5 ? 5.0 : 10.0;
  const double step = m * mag;
  int d = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  if (m == 2.5) d += 1;
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0)
    ticks.push_back(k == 0.0 ? 0.0 : k * step);
  // a coarse step can leave one tick in view: ask for more
  if (ticks.size() < 3 && target < 12) return nice_ticks(lo, hi, target + 2, decimals);
  if (decimals) *decimals = d;
  return ticks;
}

std::string tick_label(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 9), std::abs(v));
  std::string s = buf;
  if (v < 0 && s.find_first_not_of("0.") != std::string::npos) s = "\u2212" + s;  // true minus
  return s;
}

namespace {

// liang-barsky: clip segment a-b to the box; false when fully outside
bool clip_segment(Point& a, Point& b, float x0, float y0, float x1, float y1) {
  float t0 = 0, t1 = 1;
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float p[4] = {-dx, dx, -dy, dy}, q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
    } else {
      const float t = q[k] / p[k];
      if (p[k] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
    }
  }
  if (t0 > t1) return false;
  const Point a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

}  // namespace

namespace {

// decade ticks over [lo, hi] (log10 units), with 2 and 5 times them when it spans less than
// two decades; labels as plain decimals where short, powers of ten beyond
void log_ticks(double lo, double hi, std::vector<double>& ticks, std::vector<std::string>& labels) {
  const bool fine = hi - lo < 2.0;
  for (double d = std::floor(lo); d <= std::ceil(hi); d += 1.0)
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double t = d + std::log10(m);
      if (t < lo || t > hi) continue;
      ticks.push_back(t);
      const std::string exp = tick_label(d, 0);
      const double v = m * std::pow(10.0, d);
      char plain[32];
      std::snprintf(plain, sizeof plain, "%g", v);
      labels.push_back(v >= 1e-4 && v < 1e5 ? std::string(plain)
                                            : (m == 1 ? std::string() : tick_label(m, 0) + "·") + "10^{" + exp + "}");
    }
}

}  // namespace

void draw_plot(Canvas& canvas, const PixelRect& outer, const PlotSpec& in) {
  // a log axis: the plot works on log10 of it throughout, and labels its ticks as decades
  PlotSpec logged;
  if (in.log_y || in.log_x) {
    logged = in;
    const auto keep = [&](const Point& p) { return (!in.log_y || p.y > 0) && (!in.log_x || p.x > 0); };
    const auto to_log = [&](Point p) {
      if (in.log_x) p.x = static_cast<float>(std::log10(p.x));
      if (in.log_y) p.y = static_cast<float>(std::log10(p.y));
      return p;
    };
    for (PlotLine& l : logged.lines) {
      std::vector<Point> out;
      for (const Point& p : l.data)
        if (keep(p)) out.push_back(to_log(p));
      l.data = out;
    }
    std::vector<PlotMark> marks;
    for (PlotMark m : logged.marks)
      if (keep(m.at)) {
        m.at = to_log(m.at);
        marks.push_back(m);
      }
    logged.marks = marks;
    if (logged.has_marker && keep(logged.marker)) logged.marker = to_log(logged.marker);
    else logged.has_marker = false;
  }
  const PlotSpec& spec = in.log_y || in.log_x ? logged : in;
  const PixelRect f = plot_frame(outer, spec.font_px);
  const float fs = spec.font_px, tick_fs = 0.86f * fs;
  const Rgba ink = grey(30), grid = grey(228), frame = grey(90);

  // data range, padded so curves do not run along the frame
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  const auto extend = [&](const Point& p) {
    if (std::isfinite(p.x) && std::isfinite(p.y)) {
      x0 = std::min<double>(x0, p.x), x1 = std::max<double>(x1, p.x);
      y0 = std::min<double>(y0, p.y), y1 = std::max<double>(y1, p.y);
    }
  };
  for (const PlotLine& l : spec.lines)
    for (const Point& p : l.data) extend(p);
  for (const PlotMark& m : spec.marks) extend(m.at);
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  auto pad = [](double& lo, double& hi) {
    const double span = hi - lo;
    const double e = span > 0 ? 0.05 * span : std::max(0.05 * std::abs(lo), 1e-3);
    lo -= e, hi += e;
  };
  pad(x0, x1);
  pad(y0, y1);
  auto px = [&](double x) { return static_cast<float>(f.x + (x - x0) / (x1 - x0) * f.w); };
  auto py = [&](double y) { return static_cast<float>(f.y + f.h - (y - y0) / (y1 - y0) * f.h); };

  // grid and ticks
  canvas.rect(f.x, f.y, f.w, f.h, grey(255));
  int dx = 0, dy = 0;
  const int nx = std::max(2, f.w / static_cast<int>(fs * 5.5f)), ny = std::max(2, f.h / static_cast<int>(fs * 3.0f));
  std::vector<double> xt, yt;
  std::vector<std::string> xlabels, ylabels;
  if (spec.log_x) {
    log_ticks(x0, x1, xt, xlabels);
  } else {
    xt = nice_ticks(x0, x1, std::min(nx, 7), &dx);
    for (double t : xt) xlabels.push_back(tick_label(t, dx));
  }
  if (spec.log_y) {
    log_ticks(y0, y1, yt, ylabels);
  } else {
    yt = nice_ticks(y0, y1, std::min(ny, 8), &dy);
    for (double t : yt) ylabels.push_back(tick_label(t, dy));
  }
  const float tick_len = 0.35f * fs;
  for (std::size_t k = 0; k < xt.size(); ++k) {
    const float x = px(xt[k]);
    canvas.line({x, float(f.y)}, {x, float(f.y + f.h)}, 1.0f, grid);
    canvas.line({x, float(f.y + f.h)}, {x, f.y + f.h - tick_len}, 1.0f, frame);
    canvas.text(xlabels[k], x, f.y + f.h + 0.3f * fs, tick_fs, ink, Align::Centre, Align::Start);
  }
  for (std::size_t k = 0; k < yt.size(); ++k) {
    const float y = py(yt[k]);
    canvas.line({float(f.x), y}, {float(f.x + f.w), y}, 1.0f, grid);
    canvas.line({float(f.x), y}, {f.x + tick_len, y}, 1.0f, frame);
    canvas.text(ylabels[k], f.x - 0.35f * fs, y, tick_fs, ink, Align::End, Align::Centre);
  }
  // a zero line helps read loading against unloading
  if (!spec.log_y && y0 < 0 && y1 > 0) canvas.line({float(f.x), py(0)}, {float(f.x + f.w), py(0)}, 1.0f, grey(180));

  // series, clipped to the frame; long runs are thinned to ~4000 points (a few per pixel),
  // keeping the last one, so a million-row series still draws in a few milliseconds
  for (const PlotLine& l : spec.lines) {
    const size_t n = l.data.size(), stride = std::max<size_t>(1, n / 4000);
    for (size_t k = stride; k < n + stride - 1; k += stride) {
      const size_t i = std::min(k, n - 1);
      Point a{px(l.data[k - stride].x), py(l.data[k - stride].y)}, b{px(l.data[i].x), py(l.data[i].y)};
      if (!clip_segment(a, b, f.x, f.y, f.x + f.w, f.y + f.h)) continue;
      if (!l.dashed) {
        canvas.line(a, b, l.width_px, l.colour);
        continue;
      }
      // dashes of 0.6 font sizes, gaps of 0.4
      const float len = std::hypot(b.x - a.x, b.y - a.y), dash = 0.6f * fs, gap = 0.4f * fs;
      for (float s = 0; s < len; s += dash + gap) {
        const float e = std::min(len, s + dash);
        canvas.line({a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len},
                    {a.x + (b.x - a.x) * e / len, a.y + (b.y - a.y) * e / len}, l.width_px, l.colour);
      }
    }
  }
  // marked points, each label beside its point (left of it in the right third of the frame),
  // moved a row down or up, nearest first, while it would overlap a label already written or
  // leave the frame
  std::vector<std::array<float, 4>> placed;  // x0, y0, x1, y1 of the labels
  for (const PlotMark& m : spec.marks) {
    const Point p{px(m.at.x), py(m.at.y)};
    canvas.disk(p, 0.42f * fs, grey(255));
    canvas.disk(p, 0.3f * fs, m.colour);
    if (m.label.empty()) continue;
    const float lfs = 0.8f * fs, w = canvas.text_width(m.label, lfs, true);
    const bool left = p.x > f.x + 0.66f * f.w;
    const float x0 = left ? p.x - 0.5f * fs - w : p.x + 0.5f * fs;
    const float y_first = p.y - 0.1f * fs;
    float y = std::clamp(y_first, static_cast<float>(f.y) + lfs, static_cast<float>(f.y + f.h));
    for (int k = 0; k < 17; ++k) {
      const float yk = y_first + static_cast<float>((k + 1) / 2 * (k % 2 ? 1 : -1)) * 1.15f * lfs;
      if (yk - lfs < f.y || yk > f.y + f.h) continue;
      bool clash = false;
      for (const auto& r : placed) clash = clash || (x0 < r[2] && x0 + w > r[0] && yk - lfs < r[3] && yk > r[1]);
      if (!clash) {
        y = yk;
        break;
      }
    }
    // a label moved off its row gets a thin leader to its point
    if (std::fabs(y - y_first) > 0.5f * lfs) {
      const Point end{left ? x0 + w : x0, y - 0.35f * lfs};
      canvas.line(p, end, 1.0f, grey(150));
    }
    placed.push_back({x0, y - lfs, x0 + w, y});
    canvas.text(m.label, x0, y, lfs, ink, Align::Start, Align::End, false, true);
  }
  if (spec.has_marker) {
    const Point m{px(spec.marker.x), py(spec.marker.y)};
    canvas.disk(m, 0.42f * fs, grey(255));
    canvas.disk(m, 0.3f * fs, spec.marker_colour);
  }
  canvas.rect_outline(f.x, f.y, f.w, f.h, 1.0f, frame);

  // axis labels
  canvas.text(spec.x_label, f.x + 0.5f * f.w, f.y + f.h + 1.55f * fs, fs, ink, Align::Centre, Align::Start);
  const float widest = [&] {
    float w = 0;
    for (const auto& l : ylabels) w = std::max(w, canvas.text_width(l, tick_fs));
    return w;
  }();
  const float label_x = std::max<float>(outer.x + 0.1f * fs, f.x - 0.7f * fs - widest - 1.25f * fs);
  canvas.text(spec.y_label, label_x, f.y + 0.5f * f.h, fs, ink, Align::Centre, Align::Start, true);
  if (!spec.panel_tag.empty())
    canvas.text(spec.panel_tag, outer.x + 0.1f * fs, outer.y, fs, ink, Align::Start, Align::Start);

  // legend: inside the frame on a white card, in the corner that hides the fewest data points
  if (!spec.legend) return;
  std::vector<const PlotLine*> entries;
  for (const PlotLine& l : spec.lines)
    if (!l.label.empty()) entries.push_back(&l);
  const int rows = static_cast<int>(entries.size()) + (spec.has_marker ? 1 : 0);
  if (rows == 0) return;
  const float lfs = 0.86f * fs, row_h = 1.3f * lfs, swatch = 1.6f * lfs;
  float text_w = spec.has_marker ? canvas.text_width(spec.marker_label, lfs, true) : 0.0f;
  for (const PlotLine* l : entries) text_w = std::max(text_w, canvas.text_width(l->label, lfs, true));
  const float lw = swatch + 1.2f * lfs + text_w, lh = rows * row_h + 0.5f * lfs;
  float lx = f.x + 0.5f * fs, ly = f.y + 0.5f * fs;
  int fewest = -1;
  for (int corner = 0; corner < 4; ++corner) {
    const float cx = corner % 2 == 0 ? f.x + 0.5f * fs : f.x + f.w - 0.5f * fs - lw;
    const float cy = corner / 2 == 0 ? f.y + 0.5f * fs : f.y + f.h - 0.5f * fs - lh;
    int hidden = 0;
    const auto covers = [&](const Point& p) {
      const float x = px(p.x), y = py(p.y);
      return x >= cx && x <= cx + lw && y >= cy && y <= cy + lh;
    };
    for (const PlotLine& l : spec.lines)
      for (const Point& p : l.data) hidden += covers(p);
    for (const PlotMark& m : spec.marks) hidden += 50 * covers(m.at);  // a marked point counts much
    if (fewest < 0 || hidden < fewest) fewest = hidden, lx = cx, ly = cy;
  }
  canvas.rect(lx, ly, lw, lh, {255, 255, 255, 225});
  canvas.rect_outline(lx, ly, lw, lh, 1.0f, grey(200));
  float y = ly + 0.25f * lfs + 0.5f * row_h;
  for (const PlotLine* l : entries) {
    canvas.line({lx + 0.4f * lfs, y}, {lx + 0.4f * lfs + swatch, y}, std::max(2.5f, l->width_px + 1.0f), l->colour);
    canvas.text(l->label, lx + 0.8f * lfs + swatch, y, lfs, ink, Align::Start, Align::Centre, false, l->plain_label);
    y += row_h;
  }
  if (spec.has_marker) {
    canvas.disk({lx + 0.4f * lfs + 0.5f * swatch, y}, 0.3f * fs, spec.marker_colour);
    canvas.text(spec.marker_label, lx + 0.8f * lfs + swatch, y, lfs, ink, Align::Start, Align::Centre, false, true);
  }
}

}  // namespace ovallab::render::detail
