#include "ovallab/engine/simulation.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <sstream>

#include "kernels.h"

namespace ovallab {
namespace {

constexpr std::size_t kChunk = 1024;  // fixed chunks for reductions over grains

template <class Law> const void* params_of(const Material& m) { return &m.params<Law>(); }

LawStiffness stiffness_of(const Material& m, std::size_t law, const GrainGeometry& g) {
  return with_law(law, [&](auto l) {
    using Law = decltype(l);
    return Law::stiffness(m, m.params<Law>(), g);
  });
}

}  // namespace

std::size_t Material::law() const {
  if (const auto k = law_index(contact_law)) return *k;
  throw Error("material.contact_law = \"" + contact_law + "\" is no contact law; give " + law_names());
}

struct Simulation::Scratch {
  std::vector<detail::PairChunkSums> pairs;
  std::vector<detail::GrainChunkOut> grains;
};

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

CriticalStep critical_time_step(const ParticleTable& particles, const Material& material) {
  CriticalStep c;
  c.dt_s = c.translation_s = c.rotation_s = std::numeric_limits<double>::infinity();
  const std::size_t law = material.law();
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const GrainGeometry& g = particles.geometry[p];
    const LawStiffness k = stiffness_of(material, law, g);
    const double t = std::sqrt(particles.mass_kg[p] / k.translation_N_m);
    const double r = std::sqrt(particles.inertia_kg_m2[p] / k.rotation_N_m_rad);
    c.translation_s = std::min(c.translation_s, t);
    c.rotation_s = std::min(c.rotation_s, r);
    if (std::min(t, r) < c.dt_s) {
      c.dt_s = std::min(t, r);
      c.grain = static_cast<std::int32_t>(p);
    }
  }
  return c;
}

namespace {
std::string& lanes_default() {
  static std::string lanes = [] {
    const char* env = std::getenv("OVALLAB_LANES");
    return std::string(env && *env ? env : "best");
  }();
  return lanes;
}
}  // namespace
const std::string& default_lanes() { return lanes_default(); }
void set_default_lanes(const std::string& name) {
  detail::kernel_set(name);  // refuses a name that is none
  lanes_default() = name;
}

HistoryLayout history_layout(const Material& material) {
  const LawInfo& law = law_info(material.law());
  HistoryLayout h;
  h.slots = law.history;
  for (int s = 0; s < law.history; ++s) h.swap_signs.push_back(law.slots[s].swap_sign);
  if (material.damping == DampingMode::Dashpot) {
    h.dashpot_slot = h.slots++;
    h.swap_signs.push_back(+1);  // a force along n on j: the same seen from either grain
  }
  return h;
}

std::vector<std::string> lane_targets() {
  std::vector<std::string> names;
  for (const detail::KernelSet* k : detail::kernel_sets()) names.emplace_back(k->target);
  return names;
}

Simulation::Simulation(ParticleTable particles, ParticleState state, const PeriodicCell& cell,
                       const Material& material, const EngineOptions& options)
    : scratch_(std::make_unique<Scratch>()) {
  model_.particles = std::move(particles);
  model_.material = material;
  model_.options = options;
  const std::size_t n = model_.particles.size();
  if (n == 0) throw Error("the sample has no grains; give a particle count > 0");
  if (state.size() != n) throw Error("internal: particle state and table sizes differ");
  model_.law = material.law();
  kernels_ = &detail::kernel_set(options.lanes.empty() ? default_lanes() : options.lanes);
  pool_ = std::make_unique<ThreadPool>(std::max(1, options.threads));
  model_.critical = critical_time_step(model_.particles, model_.material);
  set_time_step(options.dt_s, options.force_unstable_dt);
  if (!options.fast_paths)  // a disk as a four-arc oval whose end arc is the whole circle
    for (auto& g : model_.particles.geometry) g.kind = ShapeKind::Oval;
  model_.all_disks = std::all_of(model_.particles.geometry.begin(), model_.particles.geometry.end(),
                                 [](const GrainGeometry& g) { return g.kind == ShapeKind::Disk; });
  for (double m : model_.particles.mass_kg) model_.mean_mass += m;
  model_.mean_mass /= static_cast<double>(n);
  set_damping(material.damping, material.damping_coefficient);
  data_.cell = cell;
  data_.cell.thickness_m = material.thickness_m;
  data_.cell.set(data_.cell.H);
  data_.cell.L.setZero();
  double mean_radius = 0.0;
  for (const auto& g : model_.particles.geometry) mean_radius += g.bounding_radius;
  mean_radius /= static_cast<double>(n);
  model_.wanted_skin = options.skin_fraction * mean_radius;
  data_.skin = usable_skin(model_.particles, data_.cell, model_.wanted_skin);
  data_.grains.resize(n);
  data_.theta = state.theta;
  for (std::size_t p = 0; p < n; ++p) {
    double s, c;
    sincos(state.theta[p], &s, &c);
    data_.grains[p] = {state.sx[p], state.sy[p], c, s, state.vx[p], state.vy[p], state.omega[p], model_.particles.mass_kg[p]};
  }
  model_.max_radius = model_.particles.max_bounding_radius();
  model_.H0_width = std::min(data_.cell.width_x(), data_.cell.width_y());
  model_.runaway2.resize(n);
  // a grain that moves a tenth of its half-height in one step has blown up
  for (std::size_t p = 0; p < n; ++p) model_.runaway2[p] = 0.01 * model_.particles.shape[p].b * model_.particles.shape[p].b;
  data_.disp_x.assign(n, 0.0);
  data_.disp_y.assign(n, 0.0);
  model_.history = history_layout(model_.material);
  data_.pairs.slots = model_.history.slots;
}

const char* Simulation::lane_target() const { return kernels_->target; }
std::size_t Simulation::lanes() const { return kernels_->lanes; }

void Simulation::set_time_step(double dt_s, bool force_unstable) {
  const CriticalStep& crit = model_.critical;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    std::ostringstream m;
    m << "the time step dt = " << dt_s << " s must be positive and finite";
    throw Error(m.str());
  }
  if (dt_s > crit.dt_s && !force_unstable) {
    std::ostringstream m;
    m << "time step dt = " << dt_s << " s exceeds the critical step " << crit.dt_s << " s (translation "
      << crit.translation_s << " s, rotation " << crit.rotation_s << " s, set by grain " << crit.grain
      << "); the leapfrog would blow up. Use dt <= " << 0.2 * crit.dt_s
      << " s (a fifth of critical: [time] dt_s, or dt_fraction = 0.2), or force it ([time] force_unstable = true) "
         "if you know what you are doing";
    throw Error(m.str());
  }
  model_.dt = dt_s;
}

void Simulation::set_friction(double mu) {
  // a frictionless stage carries no tangential history: its contact passes write ft = 0
  model_.material.friction = mu;
}

void Simulation::set_damping(DampingMode mode, double coefficient) {
  model_.material.damping = mode;
  model_.material.damping_coefficient = coefficient;
  // the law's normal stiffness (at the first grain: the linear laws' kn) sets the global mode's rate
  const double kn = stiffness_of(model_.material, model_.law, model_.particles.geometry.front()).normal_N_m;
  model_.damping = DampingTerms::of(mode, coefficient, kn, model_.mean_mass);
}

void Simulation::rebuild_if_needed() {
  if (!data_.need_build) return;
  // the skin that keeps one image per pair in the cell as it is now: a compression can shrink
  // the cell until a grain would touch two images of one neighbour, which the list cannot hold
  try {
    data_.skin = usable_skin(model_.particles, data_.cell, model_.wanted_skin);
  } catch (const Error& e) {
    std::ostringstream m;
    m << "at step " << data_.step << " " << e.what() << " (the cell has shrunk to that size; at the start it was "
      << model_.H0_width << " m)";
    throw Error(m.str());
  }
  build_pairs(model_.particles, data_.grains, data_.cell, data_.skin, data_.pairs, data_.neighbours);  // wraps positions
  std::fill(data_.disp_x.begin(), data_.disp_x.end(), 0.0);
  std::fill(data_.disp_y.begin(), data_.disp_y.end(), 0.0);
  data_.H_build = data_.cell.H;
  data_.need_build = false;
}

void Simulation::evaluate() {
  if (!data_.evaluated) evaluate_as(static_cast<int>(detail::PassMode::Hold));
}

namespace {
// what the pass reads and writes of a pair list, a state and a cell
detail::PairPassArgs pass_args(PairList& pairs, const Data& d, const Model& m) {
  detail::PairPassArgs a{};
  a.pi = pairs.i.data();
  a.pj = pairs.j.data();
  a.pkx = pairs.kx.data();
  a.pky = pairs.ky.data();
  a.arcs = pairs.arcs.data();
  a.touching = pairs.touching.data();
  a.sliding = pairs.sliding.data();
  a.history = pairs.history.data();
  a.stride = pairs.size();
  a.rows = reinterpret_cast<const double*>(d.grains.data());
  a.geometry = m.particles.geometry.data();
  a.inertia = m.particles.inertia_kg_m2.data();
  const Eigen::Matrix2d &H = d.cell.H, &L = d.cell.L;
  a.h[0] = H(0, 0), a.h[1] = H(0, 1), a.h[2] = H(1, 0), a.h[3] = H(1, 1);
  a.l[0] = L(0, 0), a.l[1] = L(0, 1), a.l[2] = L(1, 0), a.l[3] = L(1, 1);
  a.disk_shortcut = m.options.fast_paths;
  a.dashpot_slot = m.history.dashpot_slot;
  a.dt = m.dt;
  return a;
}
}  // namespace

void Simulation::evaluate_as(int mode_in) {
  const auto mode = static_cast<detail::PassMode>(mode_in);
  rebuild_if_needed();
  PairList& pairs = data_.pairs;
  const std::size_t m = pairs.size();
  data_.pair_force.resize(m);
  const std::size_t chunks = (m + kStressChunk - 1) / kStressChunk;
  auto& sums = scratch_->pairs;
  sums.assign(chunks, detail::PairChunkSums{});
  const LawConstants constants{&model_.material,
                               with_law(model_.law, [&](auto l) { return params_of<decltype(l)>(model_.material); }),
                               model_.damping, model_.dt};
  detail::PairPassArgs args = pass_args(pairs, data_, model_);
  args.force = reinterpret_cast<double*>(data_.pair_force.data());
  const Eigen::Matrix2d &H = data_.cell.H, &L = data_.cell.L;
  // the biaxial protocol keeps the cell rectangular: its terms in h01, h10, l01, l10 are
  // zeros, and dropping them changes no bit
  const bool rectangular = model_.options.fast_paths && H(0, 1) == 0.0 && H(1, 0) == 0.0 && L(0, 1) == 0.0 && L(1, 0) == 0.0;
  ++(rectangular ? path_counts_.rectangular_passes : path_counts_.general_passes);
  const detail::PairPassConfig config{model_.law, &constants, rectangular, model_.options.energy_budget, model_.all_disks, mode};
  // pairs are independent; each chunk of pairs adds its contacts' stress in pair order
  pool_->parallel_for(chunks, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c)
      kernels_->pair_chunk(args, config, c * kStressChunk, std::min(m, (c + 1) * kStressChunk), sums[c]);
  }, 2);
  for (std::size_t c = 0; c < chunks; ++c) {
    if (sums[c].deep < 0) continue;
    const auto e = static_cast<std::size_t>(sums[c].deep);
    const auto i = static_cast<std::size_t>(pairs.i[e]), j = static_cast<std::size_t>(pairs.j[e]);
    const GrainGeometry &gi = model_.particles.geometry[i], &gj = model_.particles.geometry[j];
    const GrainRow &ri = data_.grains[i], &rj = data_.grains[j];
    const double dsx = rj.sx + pairs.kx[e] - ri.sx, dsy = rj.sy + pairs.ky[e] - ri.sy;
    const double lx = H(0, 0) * dsx + H(0, 1) * dsy, ly = H(1, 0) * dsx + H(1, 1) * dsy;
    std::ostringstream msg;
    if (lx * lx + ly * ly == 0.0) {
      msg << "at step " << data_.step << " grains " << i << " and " << j
          << " are at the same point: their contact has no normal. Move one of them (an edit that stacks two grains), "
             "or, after a blow-up, reduce dt or the strain rate";
      throw Error(msg.str());
    }
    const ContactGeometry g = shape_contact(gi, ri.cos_t, ri.sin_t, gj, rj.cos_t, rj.sin_t, lx, ly);
    const double r = std::min(gi.radius[0], gj.radius[0]);
    msg << "at step " << data_.step << " grains " << i << " and " << j << " overlap by " << g.overlap << " m, "
        << g.overlap / r << " of the smaller end radius " << r
        << " m: beyond half of it the four-arc contact loses its meaning. The contacts are too soft for this "
           "stress (overlaps are about p d / kn): raise kn_N_m or lower the stress; a blow-up looks the same: "
           "reduce dt or the strain rate";
    throw Error(msg.str());
  }
  std::vector<StressSum> stress(chunks);
  for (std::size_t c = 0; c < chunks; ++c) {
    const double* s = sums[c].sums;
    stress[c] = {s[0], s[1], s[2], s[3], s[4], s[5], s[6], sums[c].n_contacts, sums[c].n_sliding};
  }
  data_.stress = total_stress(stress.data(), chunks, data_.cell);
  // the chunks in chunk order: the same bits for any thread count
  double elastic = 0.0;
  const unsigned channels = law_info(model_.law).channels;
  for (const auto& c : sums) {
    elastic += c.sums[7];
    if (mode != detail::PassMode::Advance) continue;
    data_.energy.friction_J += c.sums[8];
    data_.energy.dashpot_J += c.sums[9];
    if (channels & kRolling) data_.energy.rolling_J += c.sums[10];
  }
  data_.energy.elastic_J = elastic;
  data_.evaluated = true;
  if (!data_.energy_started) {
    // the budget counts from the first evaluated state
    data_.energy.initial_J = data_.energy.elastic_J + energy().kinetic_J;
    data_.energy_started = true;
  }
}

EnergyBudget Simulation::energy() const {
  EnergyBudget e = data_.energy;
  // kinetic energy of the fluctuating motion, at the half step
  double k = 0.0;
  const auto& pt = model_.particles;
  for (std::size_t p = 0; p < data_.grains.size(); ++p) {
    const GrainRow& g = data_.grains[p];
    k += 0.5 * pt.mass_kg[p] * (g.vx * g.vx + g.vy * g.vy);
    k += 0.5 * pt.inertia_kg_m2[p] * g.omega * g.omega;
  }
  e.kinetic_J = k;
  return e;
}

void Simulation::blow_up(std::size_t p) const {
  const GrainRow& g = data_.grains[p];
  double fx = 0, fy = 0, tq = 0;
  const PairList& pr = data_.pairs;
  if (data_.pair_force.size() == pr.size() && !pr.i_start.empty())
    detail::net_force(p, pr.i_start.data(), pr.j_start.data(), pr.j_pairs.data(),
                      reinterpret_cast<const double*>(data_.pair_force.data()), pr.touching.data(), fx, fy, tq);
  std::ostringstream m;
  m << "the run blew up at step " << data_.step << " (t = " << data_.time << " s): grain " << p << " has velocity ("
    << g.vx << ", " << g.vy << ") m/s, spin " << g.omega << " rad/s, net force (" << fx << ", " << fy
    << ") N. The time step " << model_.dt << " s is " << model_.dt / model_.critical.dt_s << " of the critical step "
    << model_.critical.dt_s << " s: reduce dt, the strain rate or the servo cap";
  throw Error(m.str());
}

double Simulation::integrate(const Eigen::Matrix2d& H_new_inv) {
  // the cell deforms in this step; grains keep their fractional positions (the affine field)
  // and move by their fluctuating velocity on top
  const std::size_t n = model_.particles.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  auto& out = scratch_->grains;
  out.assign(chunks, detail::GrainChunkOut{});
  const PairList& pr = data_.pairs;
  detail::GrainPassArgs a{};
  a.rows = reinterpret_cast<double*>(data_.grains.data());
  a.theta = data_.theta.data();
  a.disp_x = data_.disp_x.data();
  a.disp_y = data_.disp_y.data();
  a.inv_mass = model_.particles.inv_mass.data();
  a.inv_inertia = model_.particles.inv_inertia.data();
  a.runaway2 = model_.runaway2.data();
  a.i_start = pr.i_start.data();
  a.j_start = pr.j_start.data();
  a.j_pairs = pr.j_pairs.data();
  a.force = reinterpret_cast<const double*>(data_.pair_force.data());
  a.touching = pr.touching.data();
  a.h[0] = H_new_inv(0, 0), a.h[1] = H_new_inv(0, 1), a.h[2] = H_new_inv(1, 0), a.h[3] = H_new_inv(1, 1);
  a.dt = model_.dt;
  a.alpha = model_.damping.local_alpha;
  a.c_half = 0.5 * model_.damping.global_rate * model_.dt;
  a.global_rate = model_.damping.global_rate;
  const bool rectangular = model_.options.fast_paths && a.h[1] == 0.0 && a.h[2] == 0.0;  // no bit changes without its zeros
  ++(rectangular ? path_counts_.rectangular_passes : path_counts_.general_passes);
  const bool energy = model_.options.energy_budget;
  // chunks of 1024 grains, one a thread at least: at 2 048 grains both threads step a chunk
  pool_->parallel_for(chunks, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c)
      kernels_->grain_chunk(a, rectangular, energy, c * kChunk, std::min(n, (c + 1) * kChunk), out[c]);
  }, 1);
  // a NaN, or a grain that jumps a tenth of its half-height in one step, is a blow-up: rare,
  // so a chunk is searched for the first such grain only when it happens
  for (std::size_t c = 0; c < chunks; ++c) {
    if (!out[c].suspect) continue;
    for (std::size_t p = c * kChunk, p1 = std::min(n, (c + 1) * kChunk); p < p1; ++p) {
      const GrainRow& g = data_.grains[p];
      const double dx = g.vx * model_.dt, dy = g.vy * model_.dt;
      if (!std::isfinite(g.vx + g.vy + g.omega + g.sx + g.sy) || dx * dx + dy * dy > model_.runaway2[p]) blow_up(p);
    }
  }
  double worst = 0.0, damped = 0.0;  // the damping's energy in chunk order
  for (const auto& o : out) {
    worst = std::max(worst, o.worst);
    damped += o.damped;
  }
  if (model_.damping.local_alpha > 0.0) data_.energy.local_damping_J += damped;
  else data_.energy.global_damping_J += damped;
  return worst;
}

double Simulation::sparse_strain_increment() const {
  if (data_.stress.n_contacts > 0) return 0.0;
  double ratio = INFINITY;  // the smallest gap over its branch
  const PairList& pr = data_.pairs;
  const Eigen::Matrix2d& H = data_.cell.H;
  const bool rect = model_.options.fast_paths && H(0, 1) == 0.0 && H(1, 0) == 0.0;
  for (std::size_t e = 0; e < pr.size(); ++e) {
    const auto i = static_cast<std::size_t>(pr.i[e]), j = static_cast<std::size_t>(pr.j[e]);
    const GrainRow &gi = data_.grains[i], &gj = data_.grains[j];
    const double dsx = gj.sx + pr.kx[e] - gi.sx, dsy = gj.sy + pr.ky[e] - gi.sy;
    const double lx = rect ? H(0, 0) * dsx : H(0, 0) * dsx + H(0, 1) * dsy;
    const double ly = rect ? H(1, 1) * dsy : H(1, 0) * dsx + H(1, 1) * dsy;
    const double l = std::sqrt(lx * lx + ly * ly);
    if (!(l > 0.0)) return 0.0;
    const double ux = lx / l, uy = ly / l;
    const double gap = l - support_distance(model_.particles.geometry[i], gi.cos_t, gi.sin_t, ux, uy) -
                       support_distance(model_.particles.geometry[j], gj.cos_t, gj.sin_t, -ux, -uy);
    ratio = std::min(ratio, gap / l);
  }
  return std::clamp(0.5 * ratio, 0.0, 0.02);
}

void Simulation::step() {
  evaluate();  // the first step, or a restored state never evaluated
  // the boundary control's strain increments, then the cell they give
  const ContactStress& st = data_.stress;
  const BoundaryControl& control = data_.control;
  const double sparse = st.n_contacts == 0 ? sparse_strain_increment() : 0.0;
  const double dex = axis_strain_increment(control.x, st.sigma(0, 0), st.stiffness_xx, sparse);
  const double dey = axis_strain_increment(control.y, st.sigma(1, 1), st.stiffness_yy, sparse);
  Eigen::Matrix2d E = Eigen::Matrix2d::Zero();
  E(0, 0) = dex;
  E(1, 1) = dey;
  if (control.shear_increment != 0.0) E(0, 1) = -control.shear_increment;  // H_new = (I - E) H: H_xy += it H_yy
  PeriodicCell& cell = data_.cell;
  const Eigen::Matrix2d H_new = (Eigen::Matrix2d::Identity() - E) * cell.H;
  // S = sum f (x) l = V sigma, before and after the step: the boundary work by the trapezoid
  const Eigen::Matrix2d S0 = st.sigma * (cell.area() * cell.thickness_m);
  const double worst = integrate(H_new.inverse());

  cell.L = (H_new - cell.H) * cell.H_inv / model_.dt;
  cell.set(H_new);
  data_.strains.eps_xx += dex;
  data_.strains.eps_yy += dey;
  data_.strains.rate_xx = dex / model_.dt;
  data_.strains.rate_yy = dey / model_.dt;
  ++data_.step;
  data_.time += model_.dt;

  // rebuild before any pair can have closed in by the skin: twice the largest fluctuating
  // displacement plus the affine stretch of the longest candidate branch
  const double reach = 2.0 * model_.max_radius + data_.skin;
  const double affine = (H_new * data_.H_build.inverse() - Eigen::Matrix2d::Identity()).norm() * reach;
  if (2.0 * std::sqrt(worst) + affine >= data_.skin) data_.need_build = true;

  // contacts, forces and stress at the new positions, the springs advanced by the step's motion
  evaluate_as(static_cast<int>(detail::PassMode::Advance));
  const Eigen::Matrix2d S1 = data_.stress.sigma * (cell.area() * cell.thickness_m);
  data_.energy.boundary_work_J += 0.5 * (S0 + S1).cwiseProduct(E).sum();
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void Simulation::export_state(ParticleState& out) const {
  const std::size_t n = data_.grains.size();
  out.resize(n);
  const PairList& pr = data_.pairs;
  const bool forces = data_.evaluated && data_.pair_force.size() == pr.size() && !pr.i_start.empty();
  for (std::size_t p = 0; p < n; ++p) {
    const GrainRow& g = data_.grains[p];
    out.sx[p] = g.sx, out.sy[p] = g.sy;
    out.theta[p] = data_.theta[p];
    out.cos_theta[p] = g.cos_t, out.sin_theta[p] = g.sin_t;
    out.vx[p] = g.vx, out.vy[p] = g.vy, out.omega[p] = g.omega;
    if (forces)
      out.n_contacts[p] = detail::net_force(p, pr.i_start.data(), pr.j_start.data(), pr.j_pairs.data(),
                                            reinterpret_cast<const double*>(data_.pair_force.data()), pr.touching.data(),
                                            out.fx[p], out.fy[p], out.torque[p]);
  }
}

ParticleState Simulation::state() const {
  ParticleState s;
  export_state(s);
  return s;
}

void Simulation::export_contacts(PairList& out) const {
  const PairList& pr = data_.pairs;
  out.i = pr.i, out.j = pr.j, out.kx = pr.kx, out.ky = pr.ky;
  out.slots = pr.slots;
  out.history = pr.history;
  out.touching = pr.touching, out.sliding = pr.sliding, out.arcs = pr.arcs;
  out.i_start = pr.i_start, out.j_start = pr.j_start, out.j_pairs = pr.j_pairs;
  const std::size_t m = pr.size();
  PairList::for_each_result_array(out, [m](std::vector<double>& v) { v.assign(m, 0.0); });
  if (m == 0) return;
  // the pass over the copy, in Export mode: it writes the results and nothing else
  detail::PairPassArgs args = pass_args(out, data_, model_);
  const detail::PairResults results{out.overlap.data(), out.fn.data(), out.ft.data(), out.nx.data(), out.ny.data(),
                                    out.cx.data(),      out.cy.data(), out.lx.data(), out.ly.data()};
  args.results = &results;
  const LawConstants constants{&model_.material,
                               with_law(model_.law, [&](auto l) { return params_of<decltype(l)>(model_.material); }),
                               model_.damping, model_.dt};
  const detail::PairPassConfig config{model_.law, &constants, false, false, model_.all_disks, detail::PassMode::Export};
  detail::PairChunkSums unused;
  kernels_->pair_chunk(args, config, 0, m, unused);
}

PairList Simulation::contacts() const {
  PairList p;
  export_contacts(p);
  return p;
}

void Simulation::refuse_coincident(const ParticleState& before, const ParticleState& after) const {
  // two grains on one point have no contact normal: the pair pass would read them as touching
  // nothing. Only an edit that moves a grain can make that
  const std::size_t n = after.size();
  bool moved = false;
  for (std::size_t p = 0; p < n && !moved; ++p) moved = after.sx[p] != before.sx[p] || after.sy[p] != before.sy[p];
  if (!moved) return;
  std::vector<std::size_t> order(n);
  std::vector<std::pair<double, double>> at(n);
  for (std::size_t p = 0; p < n; ++p) order[p] = p, at[p] = {wrap_unit(after.sx[p]), wrap_unit(after.sy[p])};
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return at[i] < at[j] || (at[i] == at[j] && i < j); });
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t i = order[k - 1], j = order[k];
    if (at[i] != at[j]) continue;
    std::ostringstream m;
    m << "grains " << i << " and " << j << " would be at the same point (sx, sy) = (" << at[i].first << ", " << at[i].second
      << "): two grains on one point have no contact between them; move one of them (sx, sy of grain " << j
      << "); nothing was changed";
    throw Error(m.str());
  }
}

void Simulation::apply_edit(const ParticleState& before, const ParticleState& after) {
  const std::size_t n = model_.particles.size();
  if (after.size() != n || after.sy.size() != n || after.theta.size() != n || after.vx.size() != n ||
      after.vy.size() != n || after.omega.size() != n)
    throw Error("the edit changed the number of grains (" + std::to_string(n) + "): give every array one entry per grain");
  for (std::size_t p = 0; p < n; ++p) {
    if (after.fx[p] != before.fx[p] || after.fy[p] != before.fy[p] || after.torque[p] != before.torque[p] ||
        after.n_contacts[p] != before.n_contacts[p])
      throw Error("grain " + std::to_string(p) +
                  ": the net forces, torques and contact counts are the engine's, summed from its contacts; edit positions, "
                  "orientations or velocities");
    const double values[6] = {after.sx[p], after.sy[p], after.theta[p], after.vx[p], after.vy[p], after.omega[p]};
    const double olds[6] = {before.sx[p], before.sy[p], before.theta[p], before.vx[p], before.vy[p], before.omega[p]};
    static constexpr const char* kNames[6] = {"sx", "sy", "theta", "vx", "vy", "omega"};
    // a finite value past these is no position or angle: its digits are lost when it is wrapped
    // into the cell (fractional coordinates, 0 .. 1 the cell) or turned into cos and sin
    static constexpr double kBound[3] = {1e3, 1e3, 1e6};
    for (int k = 0; k < 6; ++k) {
      std::ostringstream m;
      m << kNames[k] << "[" << p << "] = " << values[k];
      if (!std::isfinite(values[k])) throw Error(m.str() + " (grain " + std::to_string(p) + ") is not a finite number; nothing was changed");
      if (k < 3 && values[k] != olds[k] && std::fabs(values[k]) > kBound[k]) {
        m << " (grain " << p << ") is out of range: give |" << kNames[k] << "| <= " << kBound[k]
          << (k < 2 ? " (a fractional cell coordinate: 0 .. 1 is the cell)" : " rad") << "; nothing was changed";
        throw Error(m.str());
      }
    }
    // the blow-up watch, before the step that would trip it: no grain may move or turn more
    // than that in one step
    const double dx = after.vx[p] * model_.dt, dy = after.vy[p] * model_.dt;
    const double a = model_.particles.shape[p].a, turn = after.omega[p] * model_.dt * a;
    const double max_speed = std::sqrt(model_.runaway2[p]) / model_.dt;
    if (dx * dx + dy * dy > model_.runaway2[p]) {
      std::ostringstream m;
      m << "vx[" << p << "], vy[" << p << "] = (" << after.vx[p] << ", " << after.vy[p] << ") m/s would move grain " << p
        << " more than a tenth of its half-height in one step of " << model_.dt
        << " s (the blow-up watch); give a speed of at most " << max_speed << " m/s; nothing was changed";
      throw Error(m.str());
    }
    if (turn * turn > model_.runaway2[p]) {
      std::ostringstream m;
      m << "omega[" << p << "] = " << after.omega[p] << " rad/s would turn grain " << p
        << "'s ends more than a tenth of its half-height in one step of " << model_.dt
        << " s (the blow-up watch); give |omega| at most " << max_speed / a << " rad/s; nothing was changed";
      throw Error(m.str());
    }
  }
  refuse_coincident(before, after);
  const Data kept = data_;  // all or nothing
  const EnergyBudget e0 = energy();
  const double energy_before = e0.elastic_J + e0.kinetic_J;
  const bool counting = data_.energy_started;  // else the first evaluation, below, starts the budget
  bool moved = false, changed = false;
  const Eigen::Matrix2d& H = data_.cell.H;
  for (std::size_t p = 0; p < n; ++p) {
    GrainRow& g = data_.grains[p];
    if (after.sx[p] != before.sx[p] || after.sy[p] != before.sy[p]) {
      const double dsx = after.sx[p] - before.sx[p], dsy = after.sy[p] - before.sy[p];
      data_.disp_x[p] += H(0, 0) * dsx + H(0, 1) * dsy;  // counts towards the next rebuild
      data_.disp_y[p] += H(1, 0) * dsx + H(1, 1) * dsy;
      g.sx = after.sx[p], g.sy = after.sy[p];
      moved = true;
    }
    if (after.theta[p] != before.theta[p]) {  // cos and sin follow theta only where it changed
      data_.theta[p] = after.theta[p];
      sincos(after.theta[p], &g.sin_t, &g.cos_t);
      moved = true;
    }
    if (after.vx[p] != before.vx[p] || after.vy[p] != before.vy[p] || after.omega[p] != before.omega[p]) {
      g.vx = after.vx[p], g.vy = after.vy[p], g.omega = after.omega[p];
      changed = true;
    }
  }
  if (!moved && !changed) return;
  try {
    if (moved) {
      // a grain moved further than the skin allows is seen by a new list
      double worst = 0.0;
      for (std::size_t p = 0; p < n; ++p) worst = std::max(worst, data_.disp_x[p] * data_.disp_x[p] + data_.disp_y[p] * data_.disp_y[p]);
      const double reach = 2.0 * model_.max_radius + data_.skin;
      const double affine = (H * data_.H_build.inverse() - Eigen::Matrix2d::Identity()).norm() * reach;
      if (2.0 * std::sqrt(worst) + affine >= data_.skin) data_.need_build = true;
    }
    evaluate_as(static_cast<int>(detail::PassMode::Hold));
  } catch (...) {
    data_ = kept;
    throw;
  }
  if (counting) {  // the edit's energy is energy put in
    const EnergyBudget e1 = energy();
    data_.energy.initial_J += e1.elastic_J + e1.kinetic_J - energy_before;
  }
}

void Simulation::restore(const Data& d) {
  const std::size_t n = model_.particles.size();
  if (d.grains.size() != n || d.theta.size() != n || d.disp_x.size() != n || d.disp_y.size() != n)
    throw Error("the saved state has " + std::to_string(d.grains.size()) + " grains, this sample " + std::to_string(n) +
                ": resume with the scene the state was saved with");
  const LawInfo& law = law_info(model_.law);
  if (d.pairs.slots != model_.history.slots)
    throw Error("the saved contacts keep " + std::to_string(d.pairs.slots) + " doubles of history each, this scene's contact law \"" +
                law.name + "\" with damping \"" + damping_name(model_.material.damping) + "\" keeps " +
                std::to_string(model_.history.slots) +
                ": resume with the scene the state was saved with (material.contact_law, material.damping)");
  data_ = d;
}

std::size_t Simulation::memory_bytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  const ParticleTable& pt = model_.particles;
  std::size_t b = bytes(pt.shape) + bytes(pt.geometry) + bytes(pt.mass_kg) + bytes(pt.inv_mass) + bytes(pt.inertia_kg_m2) +
                  bytes(pt.inv_inertia) + bytes(model_.runaway2);
  b += bytes(data_.grains) + bytes(data_.theta) + bytes(data_.disp_x) + bytes(data_.disp_y) + bytes(data_.pair_force);
  const PairList& pr = data_.pairs;
  PairList::for_each_index_array(pr, [&](const auto& v) { b += bytes(v); });
  b += bytes(pr.history) + bytes(pr.touching) + bytes(pr.sliding) + bytes(pr.arcs);
  b += bytes(scratch_->pairs) + bytes(scratch_->grains);
  return b;
}

}  // namespace ovallab
