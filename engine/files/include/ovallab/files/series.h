// The time series: one SeriesRow per output row of series.csv. Its columns are listed once, in
// series_table(), with their name and printf format: the header, each line and the reader of
// a line are all made from that table.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace ovallab {

struct SeriesRow {
  std::int64_t step = 0;
  double time_s = 0;
  int stage = 0, cycle = 0;
  std::string phase;
  double eps_1 = 0, eps_2 = 0, eps_v = 0, gamma = 0;
  double sxx_Pa = 0, syy_Pa = 0, sxy_Pa = 0, p_Pa = 0, q_Pa = 0, q_over_p = 0;
  double void_ratio = 0, Z = 0, Z_mech = 0;
  std::int64_t n_contacts = 0, n_sliding = 0;
  double ke_J = 0, unbalanced = 0, inertial_number = 0, dt_s = 0;
  // the energy budget (J): boundary work, elastic energy, dissipation by friction and by each
  // damping mode, and the residual as a fraction of the energy put in
  double work_J = 0, elastic_J = 0, friction_J = 0, local_damping_J = 0, dashpot_J = 0, global_damping_J = 0;
  double energy_residual = 0;
  // the fabric (fabric.h): each anisotropy's magnitude and major direction (deg from x, in
  // [0, 180)); contact normals c, normal forces n, tangential forces t, branch vectors l and
  // the grains' long axes p; the same over the strong network (f_n above the mean) and the weak
  double a_c = 0, theta_c_deg = 0, a_n = 0, theta_n_deg = 0, a_t = 0, theta_t_deg = 0, a_l = 0, theta_l_deg = 0;
  double a_p = 0, theta_p_deg = 0;
  double strong_fraction = 0;  // of the contacts
  double a_c_strong = 0, theta_c_strong_deg = 0, a_n_strong = 0, theta_n_strong_deg = 0;
  double a_t_strong = 0, theta_t_strong_deg = 0, a_l_strong = 0, theta_l_strong_deg = 0;
  double a_c_weak = 0, theta_c_weak_deg = 0, a_n_weak = 0, theta_n_weak_deg = 0;
  double a_t_weak = 0, theta_t_weak_deg = 0, a_l_weak = 0, theta_l_weak_deg = 0;
  // an undrained stage's equivalent pore pressure du = p0 - p (Pa) and r_u = du / p0 (0 when
  // drained); the cell's shear from the stage start, -(H H0^-1)_xy (compression positive, the
  // sign of sigma_xy); the axes of the major
  // principal stress and of the stage's largest compression, from y (deg); the rolling law's
  // dissipation (J)
  double du_Pa = 0, r_u = 0, gamma_xy = 0, stress_axis_deg = 0, strain_axis_deg = 0, rolling_J = 0;
  // the grains' rotations dtheta since the current half cycle began (since the stage began
  // outside cyclic stages; protocol.h, RotationReference), in degrees, counter-clockwise
  // positive: their mean, the mean of |dtheta|, the standard deviation of |dtheta| over the
  // grains, and the fraction of grains with |dtheta| > 5 degrees. The row of a reversal counts
  // the half cycle it ends.
  double rot_mean_deg = 0, rot_mean_abs_deg = 0, rot_abs_sd_deg = 0, rot_beyond_5deg = 0;
};

struct Fabric;
// the fabric columns of a row
void set_fabric_columns(SeriesRow& row, const Fabric& fabric);
// the rotation columns of a row from the grains' orientations and their reference (rad, per
// grain); all 0 when the reference is not of these grains (no step taken yet)
void set_rotation_columns(SeriesRow& row, const std::vector<double>& theta, const std::vector<double>& theta0);

struct SeriesColumn {
  const char* name;
  const char* format;  // printf format of the value
  std::variant<std::int64_t SeriesRow::*, int SeriesRow::*, double SeriesRow::*, std::string SeriesRow::*> member;
  // the range a double read back must lie in (a magnitude >= 0, a direction in [0, 180] as
  // printed, a fraction in [0, 1]); any finite number when not set
  double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
};
const std::vector<SeriesColumn>& series_table();

std::vector<std::string> series_columns();
std::string series_header();
std::string series_line(const SeriesRow& r);

struct Scene;
// what a series is checked against when it is read
struct SeriesCheck {
  const Scene* scene = nullptr;   // the run's scene: each row's stage, cycle and phase against its stages
  std::int64_t up_to_step = -1;   // keep the rows up to this step (all when < 0)
};
struct SeriesFile {
  std::vector<SeriesRow> rows;
  // the last line had no newline: a run still writing it, or a file cut short (not a row)
  bool cut = false;
  int cut_line = 0;
};
// Reads and checks a series.csv: this version's header; every row whole; every value a finite
// number (the fabric's magnitudes >= 0, its directions in [0, 180], the strong fraction in
// [0, 1]), step, stage and cycle whole numbers read as 64 bits (never wrapped); phase loading,
// unloading or empty, and empty exactly when the cycle is 0; steps increasing, stages and time
// never decreasing; with a scene, each row's stage one of its stages and its cycle and phase
// those of that stage's kind. Throws ovallab::Error naming the file, the line and the column.
SeriesFile read_series(const std::string& path, const SeriesCheck& check = {});
SeriesFile parse_series(const std::string& text, const std::string& path, const SeriesCheck& check = {});
// the rows of read_series
std::vector<SeriesRow> read_series_file(const std::string& path, std::int64_t up_to_step = -1);

}  // namespace ovallab
