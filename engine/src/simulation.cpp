#include "ovallab/engine/simulation.h"
#include "kernels.h"
#include "pass_flags.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

#include "ovallab/engine/error.h"

namespace ovallab {
namespace {

constexpr std::size_t kChunk = 1024;  // fixed chunks for reductions over grains

}  // namespace

ContactLawParams contact_law_of(const Material& m) {
  ContactLawParams l;
  l.kind = m.contact_law;
  l.law.kn = m.kn_N_m;
  l.law.kt = m.kt_N_m;
  l.law.friction = m.friction;
  l.law.rolling_friction = m.rolling_friction;
  l.law.rolling_damping = m.rolling_damping;
  return l;
}

namespace {
template <class Law> CriticalStep critical_step_of(const ParticleTable& particles, const Law& law) {
  CriticalStep c;
  c.dt_s = c.translation_s = c.rotation_s = std::numeric_limits<double>::infinity();
  const double k = law.translation_stiffness();
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const double a = particles.geometry[p].bounding_radius;
    const double t = std::sqrt(particles.mass_kg[p] / k);
    const double r = std::sqrt(particles.inertia_kg_m2[p] / law.rotation_stiffness(a));
    c.translation_s = std::min(c.translation_s, t);
    c.rotation_s = std::min(c.rotation_s, r);
    if (std::min(t, r) < c.dt_s) {
      c.dt_s = std::min(t, r);
      c.grain = static_cast<std::int32_t>(p);
    }
  }
  return c;
}
}  // namespace

CriticalStep critical_time_step(const ParticleTable& particles, const Material& material) {
  const ContactLawParams l = contact_law_of(material);
  if (l.kind == ContactLawKind::RollingResistance) return critical_step_of(particles, l.law);
  return critical_step_of(particles, static_cast<const LinearSpringSlider&>(l.law));
}

bool vector_kernels_run() { return detail::avx2_kernels_run(); }

Simulation::Simulation(ParticleTable particles, ParticleState state, const PeriodicCell& cell,
                       const Material& material, const EngineOptions& options)
    : particles_(std::move(particles)), state_(std::move(state)), cell_(cell),
      material_(material), pool_(std::make_unique<ThreadPool>(std::max(1, options.threads))),
      dt_(options.dt_s) {
  const std::size_t n = particles_.size();
  if (n == 0) throw Error("the sample has no grains; give a particle count > 0");
  if (state_.size() != n) throw Error("internal: particle state and table sizes differ");
  critical_ = critical_time_step(particles_, material_);
  set_time_step(options.dt_s, options.force_unstable_dt);
  fast_paths_ = options.fast_paths;
  energy_budget_ = options.energy_budget;
  if (!fast_paths_)  // a disk as a four-arc oval whose end arc is the whole circle
    for (auto& g : particles_.geometry) g.kind = ShapeKind::Oval;
  vector_kernels_ = options.vector_kernels && fast_paths_ && vector_kernels_run();
  all_ovals_ = std::all_of(particles_.geometry.begin(), particles_.geometry.end(),
                           [](const GrainGeometry& g) { return g.kind == ShapeKind::Oval; });
  all_disks_ = std::all_of(particles_.geometry.begin(), particles_.geometry.end(),
                           [](const GrainGeometry& g) { return g.kind == ShapeKind::Disk; });
  law_ = contact_law_of(material_);
  pairs_.rolling = law_.kind == ContactLawKind::RollingResistance;
  set_damping(material_.damping, material_.damping_coefficient);
  cell_.thickness_m = material_.thickness_m;
  cell_.set(cell_.H);
  cell_.L.setZero();
  double mean_radius = 0.0;
  for (const auto& g : particles_.geometry) mean_radius += g.bounding_radius;
  mean_radius /= static_cast<double>(n);
  wanted_skin_ = options.skin_fraction * mean_radius;
  skin_ = usable_skin(particles_, cell_, wanted_skin_);
  hot_.resize(n);
  state_.cos_theta.resize(n);
  state_.sin_theta.resize(n);
  for (std::size_t p = 0; p < n; ++p) sincos(state_.theta[p], &state_.sin_theta[p], &state_.cos_theta[p]);
  max_radius_ = particles_.max_bounding_radius();
  H0_width_ = std::min(cell_.width_x(), cell_.width_y());
  runaway2_.resize(n);
  // a grain that moves a tenth of its half-height in one step has blown up
  for (std::size_t p = 0; p < n; ++p) runaway2_[p] = 0.01 * particles_.shape[p].b * particles_.shape[p].b;
  disp_x_.assign(n, 0.0);
  disp_y_.assign(n, 0.0);
}

void Simulation::set_time_step(double dt_s, bool force_unstable) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    std::ostringstream m;
    m << "the time step dt = " << dt_s << " s must be positive and finite";
    throw Error(m.str());
  }
  if (dt_s > critical_.dt_s && !force_unstable) {
    std::ostringstream m;
    m << "time step dt = " << dt_s << " s exceeds the critical step " << critical_.dt_s
      << " s (translation " << critical_.translation_s << " s, rotation "
      << critical_.rotation_s << " s, set by grain " << critical_.grain
      << "); the leapfrog would blow up. Use dt <= " << 0.2 * critical_.dt_s
      << " s (a fifth of critical: [time] dt_s, or dt_fraction = 0.2), or force it ([time] force_unstable = true) "
         "if you know what you are doing";
    throw Error(m.str());
  }
  dt_ = dt_s;
}

void Simulation::set_friction(double mu) {
  // a frictionless stage carries no tangential history: its contact passes write ft = 0
  law_.law.friction = mu;
  material_.friction = mu;
}

void Simulation::set_damping(DampingMode mode, double coefficient) {
  material_.damping = mode;
  material_.damping_coefficient = coefficient;
  double mean_mass = 0.0;
  for (double m : particles_.mass_kg) mean_mass += m;
  mean_mass /= static_cast<double>(std::max<std::size_t>(1, particles_.size()));
  damping_ = DampingTerms::of(mode, coefficient, law_.law.normal_stiffness(), mean_mass);
  law_.law.dashpot_ratio = damping_.dashpot_ratio;
}

void Simulation::rebuild_if_needed() {
  if (!need_build_) return;
  // the skin that keeps one image per pair in the cell as it is now: a compression can shrink
  // the cell until a grain would touch two images of one neighbour, which the list cannot hold
  try {
    skin_ = usable_skin(particles_, cell_, wanted_skin_);
  } catch (const Error& e) {
    std::ostringstream m;
    m << "at step " << step_ << " " << e.what() << " (the cell has shrunk to that size; at the start it was "
      << H0_width_ << " m)";
    throw Error(m.str());
  }
  if (rows_ahead_) scatter_rows();  // the build reads and wraps the arrays
  build_pairs(particles_, state_, cell_, skin_, pairs_, neighbour_stats_);  // wraps positions
  pair_geometry_stale_ = false;  // a new list: its geometry comes with the next pass
  hot_stale_ = true;
  std::fill(disp_x_.begin(), disp_x_.end(), 0.0);
  std::fill(disp_y_.begin(), disp_y_.end(), 0.0);
  H_build_ = cell_.H;
  need_build_ = false;
}

void Simulation::evaluate() {
  if (evaluated_) return;
  rebuild_if_needed();
  contact_pass();
  forces_unsummed_ = true;  // summed by the next grain pass, or when the state is read
  evaluated_ = true;
  if (!energy_started_) {
    // the budget counts from the first evaluated state
    energy_.initial_J = energy_.elastic_J + kinetic_energy(particles_, state());
    energy_started_ = true;
  }
}

EnergyBudget Simulation::energy() const {
  EnergyBudget e = energy_;
  e.kinetic_J = kinetic_energy(particles_, state());
  return e;
}

inline void Simulation::net_force(std::size_t p, double& fx, double& fy, double& tq,
                                  std::int32_t& touching) const {
  touching = detail::net_force(p, pairs_.i_start.data(), pairs_.j_start.data(), pairs_.j_pairs.data(),
                               reinterpret_cast<const double*>(pair_force_.data()), pairs_.touching.data(), fx, fy, tq);
}

void Simulation::sum_grain_forces() const {
  pool_->parallel_for(particles_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p)
      net_force(p, state_.fx[p], state_.fy[p], state_.torque[p], state_.n_contacts[p]);
  }, ThreadPool::kMinItems);
  forces_unsummed_ = false;
}

void Simulation::scatter_rows() const {
  pool_->parallel_for(particles_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      const GrainHot& h = hot_[p];
      state_.sx[p] = h.sx;
      state_.sy[p] = h.sy;
      state_.cos_theta[p] = h.cos_t;
      state_.sin_theta[p] = h.sin_t;
      state_.vx[p] = h.vx;
      state_.vy[p] = h.vy;
      state_.omega[p] = h.omega;
    }
  }, ThreadPool::kMinItems);
  rows_ahead_ = false;
}

namespace {

// The stages of the grain pass, for one grain: damping, kick, drift and turn, watch (the net
// force is summed at the end of the step before, by sum_grain_forces). Inline, so the pass
// stays one loop over the grains.

// damping, local mode: each component opposed with its own magnitude against the motion
inline void damp_local(double& fx, double& fy, double& tq, double vx, double vy, double w, double alpha) {
  fx = damping::local(fx, vx, alpha);
  fy = damping::local(fy, vy, alpha);
  tq = damping::local(tq, w, alpha);
}

// kick: the velocities from t - dt/2 to t + dt/2; the global mode damps them time-centred,
// with c_half = c dt / 2
inline void kick(double& vx, double& vy, double& w, double fx, double fy, double tq, double im, double ii,
                 double dt, double c_half) {
  if (c_half > 0.0) {
    const double k = 1.0 / (1.0 + c_half);
    vx = (vx * (1.0 - c_half) + fx * im * dt) * k;
    vy = (vy * (1.0 - c_half) + fy * im * dt) * k;
    w = (w * (1.0 - c_half) + tq * ii * dt) * k;
  } else {
    vx += fx * im * dt;
    vy += fy * im * dt;
    w += tq * ii * dt;
  }
}

// turn: the orientation's cos and sin turned by the step's rotation, by a Taylor series to
// round-off for the small angles of quasi-static steps and sincos otherwise; one Newton step
// keeps it a unit vector
inline void turn(double& cos_t, double& sin_t, double angle) {
  double ct, st;
  if (std::fabs(angle) < 1e-3) {
    const double t2 = angle * angle;
    ct = 1.0 - t2 * (0.5 - t2 * (1.0 / 24.0));
    st = angle * (1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0)));
  } else {
    sincos(angle, &st, &ct);
  }
  const double c_old = cos_t, s_old = sin_t;
  double cn = c_old * ct - s_old * st, sn = s_old * ct + c_old * st;
  const double k = 1.5 - 0.5 * (cn * cn + sn * sn);
  cos_t = cn * k;
  sin_t = sn * k;
}

}  // namespace

double Simulation::integrate(const Eigen::Matrix2d& H_new_inv) {
  // the cell deforms in this step; grains keep their fractional positions (the affine field)
  // and move by their fluctuating velocity on top
  const double dt = dt_;
  const std::size_t n = particles_.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  // per-chunk scratch, kept between steps
  std::vector<double>& max_disp = chunk_max_disp_;
  std::vector<std::int32_t>& bad = chunk_bad_;
  max_disp.resize(chunks);  // every chunk writes its own entries
  bad.resize(chunks);
  chunk_damping_.resize(chunks);
  const double global_rate = damping_.global_rate;
  const double alpha = damping_.local_alpha;
  const double c_half = 0.5 * damping_.global_rate * dt;
  // four grains at a time (grain_kernel_avx2.cpp), the same bits. The vector pass reads and
  // writes each grain's row (hot_) and sums its net force itself; the state's arrays follow
  // when they are read (state()). The scalar loop works on the arrays.
  const bool vector = vector_kernels_ && c_half == 0.0;
  path_counts_.vector_grain_passes += vector;
  if (vector) {
    if (hot_stale_) gather_hot();
  } else {
    state();  // the arrays from the rows, the net forces summed
  }
  const bool sum_here = vector && forces_unsummed_;
  // raw pointers: the loop is long, and the compiler keeps them in registers only when it
  // need not reload them through this after each store
  double* __restrict sx = state_.sx.data();
  double* __restrict sy = state_.sy.data();
  double* __restrict theta = state_.theta.data();
  double* __restrict cos_t = state_.cos_theta.data();
  double* __restrict sin_t = state_.sin_theta.data();
  double* __restrict vx_of = state_.vx.data();
  double* __restrict vy_of = state_.vy.data();
  double* __restrict w_of = state_.omega.data();
  const double* __restrict fx_of = state_.fx.data();
  const double* __restrict fy_of = state_.fy.data();
  const double* __restrict tq_of = state_.torque.data();
  double* __restrict disp_x = disp_x_.data();
  double* __restrict disp_y = disp_y_.data();
  GrainHot* __restrict hot = hot_.data();
  const double* __restrict inv_mass = particles_.inv_mass.data();
  const double* __restrict inv_inertia = particles_.inv_inertia.data();
  const double* __restrict mass = particles_.mass_kg.data();
  const double* __restrict runaway2 = runaway2_.data();
  const double h00 = H_new_inv(0, 0), h01 = H_new_inv(0, 1), h10 = H_new_inv(1, 0), h11 = H_new_inv(1, 1);
  const bool rectangular = fast_paths_ && h01 == 0.0 && h10 == 0.0;  // no bit changes without its zeros
  ++(rectangular ? path_counts_.rectangular_passes : path_counts_.general_passes);
  const detail::GrainKernelArgs kernel{theta, reinterpret_cast<double*>(hot), fx_of, fy_of, tq_of,
                                       pairs_.i_start.data(), pairs_.j_start.data(), pairs_.j_pairs.data(),
                                       reinterpret_cast<const double*>(pair_force_.data()), pairs_.touching.data(),
                                       disp_x, disp_y, inv_mass, inv_inertia, runaway2, h00, h01, h10, h11, dt, alpha};
  const auto chunk = [&](auto rectangular_cell, auto energy_budget, std::size_t c) {
    constexpr bool kRect = decltype(rectangular_cell)::value;
    constexpr bool kEnergy = decltype(energy_budget)::value;  // the damping's energy, when asked for
    double worst = 0.0, damped = 0.0;
    // blow-up watch, per chunk: a NaN or an infinity anywhere makes the sum non-finite
    double all = 0.0, jump = -1.0;
    const std::size_t p1 = std::min(n, (c + 1) * kChunk);
    std::size_t p_start = c * kChunk;
    if (vector) {
      bool suspect = false;
      p_start = sum_here ? detail::avx2_grains<kRect, kEnergy, true>(kernel, p_start, p1, worst, damped, suspect)
                         : detail::avx2_grains<kRect, kEnergy, false>(kernel, p_start, p1, worst, damped, suspect);
      if (suspect) jump = 1.0;  // the search below decides
    }
    for (std::size_t p = p_start; p < p1; ++p) {
      // the net force of the current positions
      double fx, fy, tq;
      if (sum_here) {
        std::int32_t touching;
        net_force(p, fx, fy, tq, touching);
      } else {
        fx = fx_of[p], fy = fy_of[p], tq = tq_of[p];
      }
      const GrainHot& row = hot[p];
      double vx = vector ? row.vx : vx_of[p], vy = vector ? row.vy : vy_of[p], w = vector ? row.omega : w_of[p];
      double cos_p = vector ? row.cos_t : cos_t[p], sin_p = vector ? row.sin_t : sin_t[p];
      const double x0 = vector ? row.sx : sx[p], y0 = vector ? row.sy : sy[p];
      const double fx0 = fx, fy0 = fy, tq0 = tq, vx0 = vx, vy0 = vy, w0 = w;
      // damping
      if (alpha > 0.0) damp_local(fx, fy, tq, vx, vy, w, alpha);
      // kick
      kick(vx, vy, w, fx, fy, tq, inv_mass[p], inv_inertia[p], dt, c_half);
      // the energy the damping took: its force against the mid-step velocity
      if (kEnergy && alpha > 0.0)
        damped += 0.5 * dt * ((fx0 - fx) * (vx0 + vx) + (fy0 - fy) * (vy0 + vy) + (tq0 - tq) * (w0 + w));
      if (kEnergy && c_half > 0.0) {
        const double mx = 0.5 * (vx0 + vx), my = 0.5 * (vy0 + vy), mw = 0.5 * (w0 + w);
        damped += global_rate * dt * (mass[p] * (mx * mx + my * my) + mw * mw / inv_inertia[p]);
      }
      // drift and turn, in the deformed cell's fractional coordinates
      const double dx = vx * dt, dy = vy * dt;
      const double x = x0 + (kRect ? h00 * dx : h00 * dx + h01 * dy);
      const double y = y0 + (kRect ? h11 * dy : h10 * dx + h11 * dy);
      const double angle = w * dt;
      theta[p] += angle;
      turn(cos_p, sin_p, angle);
      if (!vector) {
        vx_of[p] = vx;
        vy_of[p] = vy;
        w_of[p] = w;
        sx[p] = x;
        sy[p] = y;
        cos_t[p] = cos_p;
        sin_t[p] = sin_p;
      }
      // the next contact pass reads the grain from here
      hot[p] = {x, y, cos_p, sin_p, vx, vy, w, mass[p]};
      // watch: the displacement since the last build, and signs of a blow-up
      const double ux = disp_x[p] + dx, uy = disp_y[p] + dy;
      disp_x[p] = ux;
      disp_y[p] = uy;
      worst = std::max(worst, ux * ux + uy * uy);
      all += vx + vy + w + x + y;
      jump = std::max(jump, dx * dx + dy * dy - runaway2[p]);
    }
    max_disp[c] = worst;
    chunk_damping_[c] = damped;
    // a NaN, or a grain that jumps a tenth of its half-height in one step, is a blow-up:
    // rare, so the chunk is searched for the first such grain only when it happens
    bad[c] = -1;
    if (!std::isfinite(all) || !(jump <= 0.0)) {
      for (std::size_t p = c * kChunk; p < p1; ++p) {
        const GrainHot& row = hot[p];  // the new state in either pass
        const double dx = row.vx * dt, dy = row.vy * dt;
        if (!std::isfinite(row.vx + row.vy + row.omega + row.sx + row.sy) || dx * dx + dy * dy > runaway2[p]) {
          bad[c] = static_cast<std::int32_t>(p);
          break;
        }
      }
    }
  };
  // chunks of 1024 grains, one a thread at least: at 2 048 grains both threads step a chunk
  // (the pair pass, three pairs a grain, splits there already)
  pool_->parallel_for(chunks, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c) {
      detail::with_pass_flags(rectangular, energy_budget_, c, chunk);
    }
  }, 1);
  if (vector) rows_ahead_ = true;
  for (std::size_t c = 0; c < chunks; ++c) {
    if (bad[c] < 0) continue;
    const auto p = static_cast<std::size_t>(bad[c]);
    const ParticleState& st = state();  // the arrays, from the rows
    std::ostringstream m;
    m << "the run blew up at step " << step_ << " (t = " << time_ << " s): grain " << p
      << " has velocity (" << st.vx[p] << ", " << st.vy[p] << ") m/s, spin "
      << st.omega[p] << " rad/s, net force (" << st.fx[p] << ", " << st.fy[p]
      << ") N. The time step " << dt_ << " s is " << dt_ / critical_.dt_s
      << " of the critical step " << critical_.dt_s
      << " s: reduce dt, the strain rate or the servo cap";
    throw Error(m.str());
  }
  double worst = 0.0;
  for (double d : max_disp) worst = std::max(worst, d);
  double damped = 0.0;  // in chunk order
  for (double d : chunk_damping_) damped += d;
  if (alpha > 0.0) energy_.local_damping_J += damped;
  else energy_.global_damping_J += damped;
  return worst;
}

double Simulation::sparse_strain_increment() const {
  if (stress_.n_contacts > 0) return 0.0;
  double ratio = INFINITY;  // the smallest gap over its branch
  const PairList& pairs = this->pairs();  // the geometry, if the pass kept it in registers
  const ParticleState& st = state();       // the orientations, if the grain pass kept them in its rows
  for (std::size_t e = 0; e < pairs.size(); ++e) {
    const double lx = pairs.lx[e], ly = pairs.ly[e], l = std::sqrt(lx * lx + ly * ly);
    if (!(l > 0.0)) return 0.0;
    const auto i = static_cast<std::size_t>(pairs.i[e]), j = static_cast<std::size_t>(pairs.j[e]);
    const double ux = lx / l, uy = ly / l;
    const double gap = l - support_distance(particles_.geometry[i], st.cos_theta[i], st.sin_theta[i], ux, uy) -
                       support_distance(particles_.geometry[j], st.cos_theta[j], st.sin_theta[j], -ux, -uy);
    ratio = std::min(ratio, gap / l);
  }
  return std::clamp(0.5 * ratio, 0.0, 0.02);
}

void Simulation::step() {
  evaluate();  // the first step, or after an edit
  // the boundary control's strain increments, then the cell they give
  const double sparse = stress_.n_contacts == 0 ? sparse_strain_increment() : 0.0;
  const double dex = axis_strain_increment(control_.x, stress_.sigma(0, 0), stress_.stiffness_xx, sparse);
  const double dey = axis_strain_increment(control_.y, stress_.sigma(1, 1), stress_.stiffness_yy, sparse);
  Eigen::Matrix2d E = Eigen::Matrix2d::Zero();
  E(0, 0) = dex;
  E(1, 1) = dey;
  if (control_.shear_increment != 0.0) E(0, 1) = -control_.shear_increment;  // H_new = (I - E) H: H_xy += it H_yy
  const Eigen::Matrix2d H_new = (Eigen::Matrix2d::Identity() - E) * cell_.H;
  // S = sum f (x) l = V sigma, before and after the step: the boundary work by the trapezoid
  const Eigen::Matrix2d S0 = stress_.sigma * (cell_.area() * cell_.thickness_m);
  const double worst = integrate(H_new.inverse());

  cell_.L = (H_new - cell_.H) * cell_.H_inv / dt_;
  cell_.set(H_new);
  strains_.eps_xx += dex;
  strains_.eps_yy += dey;
  strains_.rate_xx = dex / dt_;
  strains_.rate_yy = dey / dt_;
  ++step_;
  time_ += dt_;

  // rebuild before any pair can have closed in by the skin: twice the largest fluctuating
  // displacement plus the affine stretch of the longest candidate branch
  const double reach = 2.0 * max_radius_ + skin_;
  const double affine = (H_new * H_build_.inverse() - Eigen::Matrix2d::Identity()).norm() * reach;
  if (2.0 * std::sqrt(worst) + affine >= skin_) need_build_ = true;

  // contacts, forces and stress at the new positions
  evaluated_ = false;
  evaluate();
  const Eigen::Matrix2d S1 = stress_.sigma * (cell_.area() * cell_.thickness_m);
  energy_.boundary_work_J += 0.5 * (S0 + S1).cwiseProduct(E).sum();
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
  state();  // a reference to the arrays taken before the run follows it
}

Simulation::Snapshot Simulation::save() const {
  Snapshot s;
  s.state = state();
  s.cell = cell_;
  s.pairs = pairs();
  s.strains = strains_;
  s.stress = stress_;
  s.disp_x = disp_x_;
  s.disp_y = disp_y_;
  s.H_build = H_build_;
  s.step = step_;
  s.builds = neighbour_stats_.builds;
  s.time = time_;
  s.need_build = need_build_;
  s.evaluated = evaluated_;
  s.energy = energy_;
  return s;
}

void Simulation::restore(const Snapshot& s) {
  if (s.pairs.rolling != pairs_.rolling)
    throw Error(std::string("the saved contacts keep ") + (s.pairs.rolling ? "a rolling spring" : "no rolling spring") +
                ", this scene's contact law " + (pairs_.rolling ? "does" : "does not") +
                ": resume with the scene the state was saved with (material.contact_law)");
  state_ = s.state;
  rows_ahead_ = forces_unsummed_ = false;  // the saved arrays are the state
  cell_ = s.cell;
  pairs_ = s.pairs;
  pair_geometry_stale_ = false;
  strains_ = s.strains;
  stress_ = s.stress;
  disp_x_ = s.disp_x;
  disp_y_ = s.disp_y;
  H_build_ = s.H_build;
  step_ = s.step;
  neighbour_stats_.builds = s.builds;
  time_ = s.time;
  need_build_ = s.need_build;
  evaluated_ = s.evaluated;
  energy_ = s.energy;
  energy_started_ = s.evaluated;
  hot_stale_ = true;
  // the skin of the last build, as the uninterrupted run had it
  PeriodicCell built = cell_;
  built.set(H_build_);
  skin_ = usable_skin(particles_, built, wanted_skin_);
}

}  // namespace ovallab
