// The immutable frame snapshot that the renderer draws.
//
// The engine (or a saved snapshot on disk) fills a Frame; the renderer only reads it. The
// renderer never includes engine headers: this struct is the whole interface between them,
// as b2DebugDraw is for Box2D and mjvScene for MuJoCo.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ovallab::render {

// One oval, in world coordinates (m). The body frame has its long axis along x, rotated by
// theta (rad) counter-clockwise. Four-arc oval: half-width a, half-height b <= a, end-arc
// radius r_end (0 < r_end < b) and side-arc radius r_side, both as the engine built them (the
// renderer derives no shape); a disk has r_side = 0.
struct ParticleView {
  double x = 0, y = 0, theta = 0;
  double a = 0, b = 0, r_end = 0, r_side = 0;
  double fn_sum_N = 0;       // sum of contact normal force magnitudes on the grain (N)
  int n_contacts = 0;        // coordination of the grain
  double omega_rad_s = 0;    // angular velocity (rad/s)
  double vx_fluct = 0, vy_fluct = 0;  // velocity relative to the cell's affine field (m/s)
};

// One contact. Branch vector from the centre of i to the centre of the periodic image of j
// that touches i: (xi, yi) -> (xi + lx, yi + ly). The chain segment may leave the cell; the
// renderer splits it at the periodic boundary.
struct ContactView {
  int i = 0, j = 0;
  double xi = 0, yi = 0;   // centre of i (m), inside the cell
  double lx = 0, ly = 0;   // branch vector (m)
  double fn_N = 0, ft_N = 0;
  bool sliding = false;
};

// One row of the time series, enough for the report plots.
struct SeriesPoint {
  double eps_1 = 0, eps_2 = 0, eps_v = 0, gamma = 0;  // strains, compression positive
  double q_over_p = 0, p_Pa = 0, Z = 0, void_ratio = 0;
  int cycle = 0;
  int stage = 0;  // index of the protocol stage
};

// A rose diagram: a polar histogram over directions in [0, 180) deg (drawn mirrored over the
// full turn, since a normal and its reverse, an axis and its reverse, are one direction), each
// quantity normalised to a mean of 1 so that an isotropic fabric is the unit circle.
struct RoseView {
  std::string title;                 // e.g. "contact normals"
  std::vector<double> filled;        // petals, one per bin from 0 deg (e.g. 2 pi E(theta) by count)
  std::vector<double> outline;       // a second quantity as a closed line (empty: none)
  std::string filled_label, outline_label;
  double fit_a = 0, fit_theta_deg = 0;  // the fit 1 + a cos 2 (t - theta), dashed (a = 0: none)
  std::string note;                  // written under the rose (e.g. "a_c = 0.21 at 88 deg")
};

// A chart that is not one of the paper's figures (the energy budget, the speed/accuracy trade, a
// stage kind's own plots): lines, labelled points and dashed reference levels, in panels.
struct ChartLine {
  std::vector<double> x, y;
  std::string label;      // "" = not in the legend
  int colour = -1;        // index into the run colours; -1 = the line's own index
  bool dashed = false;    // a reference level (noise floor, seed scatter)
  bool muted = false;     // grey (earlier cycles behind the last ones)
};
struct ChartPoint {
  double x = 0, y = 0;
  std::string label;      // written beside the point
  int colour = 0;
};
struct ChartPanel {
  std::string title, x_label, y_label;  // labels take the light markup (_x subscripts)
  bool log_y = false;                   // decades on y (values <= 0 are left out)
  bool log_x = false;                   // decades on x
  std::vector<ChartLine> lines;
  std::vector<ChartPoint> points;
  bool has_now = false;                 // the current state, marked "now"
  double now_x = 0, now_y = 0;
  bool legend = true;
};

struct Frame {
  // periodic cell: columns h0 = (cell[0], cell[1]) and h1 = (cell[2], cell[3]) span the cell,
  // lower-left corner at the origin (m)
  double cell[4] = {1, 0, 0, 1};
  std::vector<ParticleView> particles;
  std::vector<ContactView> contacts;
  std::vector<SeriesPoint> series;  // the run so far, oldest first
  // the point of `series` marked "now" (a cursor moved back through a run); -1: the last
  std::int64_t now_index = -1;
  // the plots of the stage under way, as its kind asks for them (empty: the paper's four of
  // `series`)
  std::vector<ChartPanel> panels;
  std::int64_t step = 0;
  double time_s = 0;
  std::string stage_name;  // e.g. "compression 100 kPa", "cyclic shear"
  int cycle = 0;
  std::string phase;       // "loading" / "unloading" / ""
  std::string title;       // shown in the figure header, e.g. the scene name
  std::vector<RoseView> roses;  // the fabric, drawn beside the plots (ScenePlots) when present
};

}  // namespace ovallab::render
