// render_demo: a synthetic frame of 8192 ovals with ~12000 contacts and a cyclic q/p series,
// rendered 20 times at 1920x1080 (ScenePlots) through OSMesa; prints the median time per frame
// for drawing, read-back and PNG encoding, and writes /tmp/render_demo.png and
// /tmp/render_figure.png.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ovallab/engine/oval.h"
#include "ovallab/render/osmesa_context.h"
#include "ovallab/render/renderer.h"

using namespace ovallab::render;

namespace {

Frame synthetic_frame(int n_particles, int n_contacts, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame f;
  // a sheared cell holding a full grid of nx x ny grains at equal spacing: h0 = (1, 0),
  // h1 = (0.1, ny / nx); 8192 = 128 x 64
  const int side = 128, rows = (n_particles + side - 1) / side;
  const double spacing = 1.0 / side;
  f.cell[0] = 1.0, f.cell[1] = 0.0, f.cell[2] = 0.1, f.cell[3] = rows * spacing;
  const double aspect_ratios[4] = {1.0, 1.25, 1.43, 1.67};
  for (int k = 0; k < n_particles; ++k) {
    const double s0 = (k % side + 0.5) / side, s1 = (k / side + 0.5) / rows;
    ParticleView p;
    p.x = f.cell[0] * s0 + f.cell[2] * s1;
    p.y = f.cell[1] * s0 + f.cell[3] * s1;
    p.theta = 3.14159265 * u(rng);
    const ovallab::OvalShape shape = ovallab::OvalShape::make(0.49 * spacing, 0.49 * spacing / aspect_ratios[k % 4]);
    p.a = shape.a;
    p.b = shape.b;
    p.r_end = shape.end_radius;
    p.r_side = shape.disk ? 0.0 : shape.side_radius;
    p.omega_rad_s = 2.0 * (u(rng) - 0.5);
    p.vx_fluct = 0.01 * (u(rng) - 0.5), p.vy_fluct = 0.01 * (u(rng) - 0.5);
    f.particles.push_back(p);
  }
  // contacts with the right and upper grid neighbours, periodic, chosen at random
  std::vector<std::pair<int, int>> pairs;
  for (int k = 0; k < n_particles; ++k) {
    const int i = k % side, j = k / side;
    const int right = j * side + (i + 1) % side, up = ((j + 1) % rows) * side + i;
    if (right < n_particles) pairs.push_back({k, right});
    if (up < n_particles) pairs.push_back({k, up});
  }
  std::shuffle(pairs.begin(), pairs.end(), rng);
  pairs.resize(std::min<size_t>(pairs.size(), n_contacts));
  std::exponential_distribution<double> force(1.0 / 50.0);  // mean 50 N
  for (auto [a, b] : pairs) {
    const ParticleView& pa = f.particles[a];
    const ParticleView& pb = f.particles[b];
    // branch vector to the nearest image of b (fractional minimum image)
    double d0 = double(b % side - a % side) / side, d1 = double(b / side - a / side) / rows;
    d0 -= std::round(d0), d1 -= std::round(d1);
    ContactView c;
    c.i = a, c.j = b, c.xi = pa.x, c.yi = pa.y;
    c.lx = f.cell[0] * d0 + f.cell[2] * d1;
    c.ly = f.cell[1] * d0 + f.cell[3] * d1;
    c.fn_N = force(rng);
    f.contacts.push_back(c);
    f.particles[a].fn_sum_N += c.fn_N, f.particles[b].fn_sum_N += c.fn_N;
    ++f.particles[a].n_contacts, ++f.particles[b].n_contacts;
    (void)pb;
  }
  f.step = 123456;
  f.time_s = 1.2345;
  f.stage_name = "cyclic shear";
  f.title = "render_demo (synthetic)";
  return f;
}

// hysteresis loops: q/p follows the strain with a lag that flips at each reversal
std::vector<SeriesPoint> cyclic_series(int cycles, int points_per_cycle, double amplitude, double qp_peak,
                                       double dilation, double z0) {
  std::vector<SeriesPoint> s;
  for (int k = 0; k <= cycles * points_per_cycle; ++k) {
    const double t = double(k) / points_per_cycle;  // cycles
    const double phase = t - std::floor(t);
    const double tri = phase < 0.5 ? 4 * phase - 1 : 3 - 4 * phase;  // -1 .. 1
    SeriesPoint p;
    p.eps_1 = amplitude * tri;
    const double loading = phase < 0.5 ? 1.0 : -1.0;
    p.q_over_p = qp_peak * std::tanh(2.5 * tri + 0.8 * loading) * (1.0 - 0.04 * std::floor(t));
    p.gamma = 2.0 * p.eps_1;
    p.eps_v = -dilation * (t * 0.6 + 0.4 * std::abs(tri));
    p.Z = z0 - 0.35 * (1 - std::exp(-t)) - 0.1 * std::abs(tri);
    p.cycle = static_cast<int>(std::floor(t)) + 1;
    p.stage = 1;
    s.push_back(p);
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const int width = 1920, height = 1080, frames = 20;
  Frame frame = synthetic_frame(8192, 12000, 7);
  frame.series = cyclic_series(4, 200, 0.02, 0.45, 0.004, 4.2);
  frame.series.resize(frame.series.size() - 70);  // stop mid-cycle so the marker is inside a loop
  frame.cycle = frame.series.back().cycle;
  frame.phase = "unloading";

  OsmesaContext context(width, height);
  Renderer renderer(OsmesaContext::loader());
  RenderSettings settings;
  settings.layout = Layout::ScenePlots;

  using clock = std::chrono::steady_clock;
  auto ms = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::vector<double> t_draw, t_read, t_glread, t_png;
  for (int k = 0; k < frames; ++k) {
    const auto t0 = clock::now();
    renderer.draw(frame, settings, width, height);
    renderer.finish();
    const auto t1 = clock::now();
    const auto rgba = context.read_pixels();  // the headless path: copy of the osmesa buffer
    const auto t2 = clock::now();
    if (k % 4 == 0) {
      const auto gl_rgba = renderer.read_pixels(width, height);  // the generic path (glReadPixels)
      t_glread.push_back(ms(t2, clock::now()));
    }
    const auto t3 = clock::now();
    if (k < 5) write_png("/tmp/render_demo.png", width, height, rgba);
    const auto t4 = clock::now();
    t_draw.push_back(ms(t0, t1));
    t_read.push_back(ms(t1, t2));
    if (k < 5) t_png.push_back(ms(t3, t4));
  }
  std::printf("1920x1080 ScenePlots, %zu ovals, %zu contacts, %zu series points, %d frames\n",
              frame.particles.size(), frame.contacts.size(), frame.series.size(), frames);
  std::printf("median ms per frame: draw %.1f + read %.1f = %.1f (fastest draw %.1f); "
              "glReadPixels read %.1f; png encode %.1f\n",
              median(t_draw), median(t_read), median(t_draw) + median(t_read),
              *std::min_element(t_draw.begin(), t_draw.end()), median(t_glread), median(t_png));

  std::vector<RunSeries> runs = {{"AR = 1.25", cyclic_series(4, 200, 0.02, 0.42, 0.006, 3.9)},
                                 {"AR = 1.43", cyclic_series(4, 200, 0.02, 0.47, 0.005, 4.1)},
                                 {"AR = 1.67", cyclic_series(4, 200, 0.02, 0.52, 0.004, 4.3)}};
  context.resize(1600, 1200);
  renderer.draw_figure(runs, FigureKind::AllFour, 1600, 1200);
  write_png("/tmp/render_figure.png", 1600, 1200, context.read_pixels());
  renderer.draw_figure(runs, FigureKind::StressRatioAxialStrain, 1600, 1200);
  write_png("/tmp/render_fig2.png", 1600, 1200, context.read_pixels());
  std::printf("wrote /tmp/render_demo.png, /tmp/render_figure.png, /tmp/render_fig2.png\n");
  return 0;
}
