#include "colour.h"

#include <algorithm>
#include <cmath>

#include "colormap_tables.h"

namespace ovallab::render {

using detail::k_cividis;
using detail::k_magma;
using detail::k_viridis;

std::array<std::uint8_t, 3> colour_map_rgb(ColourMap map, double t) {
  const float(*table)[3] = map == ColourMap::Magma ? k_magma : map == ColourMap::Cividis ? k_cividis : k_viridis;
  if (!(t > 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  const double x = t * 255.0;
  const int i = std::min(static_cast<int>(x), 254);
  const double w = x - i;
  std::array<std::uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c) {
    const double v = (1.0 - w) * table[i][c] + w * table[i + 1][c];
    rgb[c] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  }
  return rgb;
}

std::array<std::uint8_t, 3> run_colour(int k) {
  // okabe-ito, colour-blind safe, without its yellow (unreadable on white)
  static const std::array<std::uint8_t, 3> palette[] = {
      {0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
      {230, 159, 0}, {86, 180, 233}, {0, 0, 0}};
  const int n = static_cast<int>(sizeof palette / sizeof palette[0]);
  return palette[((k % n) + n) % n];
}

ColourRange colour_range(const Frame& frame, const RenderSettings& settings) {
  if (!settings.auto_range) return {settings.range_min, settings.range_max};
  std::vector<double> v;
  v.reserve(frame.particles.size());
  const bool signed_q = settings.colour_by == ColourQuantity::AngularVelocity;
  for (const auto& p : frame.particles) {
    const double x = detail::quantity_value(p, settings.colour_by);
    v.push_back(signed_q ? std::abs(x) : x);
  }
  ColourRange r = detail::auto_range(std::move(v));
  // spin has no sign preference: centre the map on zero
  if (signed_q) r.min = -r.max;
  return r;
}

}  // namespace ovallab::render

namespace ovallab::render::detail {

double quantity_value(const ParticleView& p, ColourQuantity q) {
  switch (q) {
    case ColourQuantity::NormalForceSum: return p.fn_sum_N;
    case ColourQuantity::Coordination: return p.n_contacts;
    case ColourQuantity::AngularVelocity: return p.omega_rad_s;
    case ColourQuantity::FluctuatingSpeed: return std::hypot(p.vx_fluct, p.vy_fluct);
  }
  return 0.0;
}

std::string quantity_label(ColourQuantity q) {
  switch (q) {
    case ColourQuantity::NormalForceSum: return "Σf_n (N)";
    case ColourQuantity::Coordination: return "coordination (contacts)";
    case ColourQuantity::AngularVelocity: return "ω (rad/s)";
    case ColourQuantity::FluctuatingSpeed: return "|v_{fluct}| (m/s)";
  }
  return "";
}

ColourRange auto_range(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
               values.end());
  double hi = 0.0;
  if (!values.empty()) {
    const size_t k = static_cast<size_t>(std::floor(0.98 * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    hi = values[k];
  }
  if (!(hi > 0.0)) hi = 1.0;  // all zero (e.g. before any contact): a unit span
  return {0.0, hi};
}

Rgba to_rgba(const std::array<std::uint8_t, 3>& rgb, std::uint8_t alpha) {
  return {rgb[0], rgb[1], rgb[2], alpha};
}

Rgba grey(int level, std::uint8_t alpha) {
  const auto l = static_cast<std::uint8_t>(std::clamp(level, 0, 255));
  return {l, l, l, alpha};
}

double grain_half_height_px(const Frame& frame, double px_per_m) {
  if (frame.particles.empty()) return 10.0;
  double b_sum = 0;
  for (const auto& p : frame.particles) b_sum += p.b;
  return px_per_m * b_sum / static_cast<double>(frame.particles.size());
}

bool dense_scene(const Frame& frame, double px_per_m) { return grain_half_height_px(frame, px_per_m) < 2.0; }

Rgba faded(const Rgba& c, const std::array<float, 3>& background) {
  Rgba o = c;
  for (int k = 0; k < 3; ++k) o[k] = static_cast<std::uint8_t>(std::lround(0.5 * c[k] + 0.5 * 255.0 * background[k]));
  return o;
}

}  // namespace ovallab::render::detail
