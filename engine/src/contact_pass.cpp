// The pair loop of a step: narrow phase, contact law and the stress, in one pass.
#include <algorithm>

#include "ovallab/engine/simulation.h"

namespace ovallab {

void Simulation::gather_hot() {
  pool_->parallel_for(particles_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) {
      hot_[p] = {state_.sx[p], state_.sy[p], state_.cos_theta[p], state_.sin_theta[p], state_.vx[p],
                 state_.vy[p], state_.omega[p], particles_.mass_kg[p]};
    }
  }, ThreadPool::kMinItems);
  hot_stale_ = false;
}

void Simulation::contact_pass() {
  if (hot_stale_) gather_hot();
  const Eigen::Matrix2d H = cell_.H, L = cell_.L;
  const std::size_t m = pairs_.size();
  pair_force_.resize(m);
  const std::size_t chunks = (m + kStressChunk - 1) / kStressChunk;
  stress_chunks_.assign(chunks, StressSum{});
  const double dt = dt_, kn = law_.kn;
  // pairs are independent; each chunk of pairs adds its contacts' stress in pair order
  pool_->parallel_for(chunks, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c) {
      StressSum stress;
      const std::size_t e_end = std::min(m, (c + 1) * kStressChunk);
      for (std::size_t e = c * kStressChunk; e < e_end; ++e) {
        const int i = pairs_.i[e], j = pairs_.j[e];
        const GrainHot& hi = hot_[i];
        const GrainHot& hj = hot_[j];
        const double dsx = hj.sx + pairs_.kx[e] - hi.sx;
        const double dsy = hj.sy + pairs_.ky[e] - hi.sy;
        const double lx = H(0, 0) * dsx + H(0, 1) * dsy, ly = H(1, 0) * dsx + H(1, 1) * dsy;
        const GrainGeometry& gi = particles_.geometry[i];
        const GrainGeometry& gj = particles_.geometry[j];
        const double reach = gi.bounding_radius + gj.bounding_radius;
        ContactGeometry g;
        g.overlap = -1.0;
        if (lx * lx + ly * ly < reach * reach)
          g = oval_contact(gi, hi.cos_t, hi.sin_t, gj, hj.cos_t, hj.sin_t, lx, ly, &pairs_.arcs[e]);
        pairs_.lx[e] = lx;
        pairs_.ly[e] = ly;
        if (!(g.overlap > 0.0)) {
          // an open contact forgets its history
          pairs_.touching[e] = 0;
          pairs_.sliding[e] = 0;
          pairs_.ft[e] = 0.0;
          pairs_.fn[e] = 0.0;
          pair_force_[e] = {0.0, 0.0, 0.0, 0.0};
          continue;
        }
        // velocity of j's material point relative to i's: fluctuations, spins and the
        // affine field across the branch vector
        const double rjx = g.cx - lx, rjy = g.cy - ly;  // contact point from the centre of j
        const double vrx = hj.vx - hj.omega * rjy - hi.vx + hi.omega * g.cy + L(0, 0) * lx + L(0, 1) * ly;
        const double vry = hj.vy + hj.omega * rjx - hi.vy - hi.omega * g.cx + L(1, 0) * lx + L(1, 1) * ly;
        const double vn = vrx * g.nx + vry * g.ny;
        const double vt = -vrx * g.ny + vry * g.nx;
        const double mi = hi.mass, mj = hj.mass;
        const ContactForce f = linear_spring_slider(law_, g.overlap, vn, vt,
                                                    pairs_.touching[e] ? pairs_.ft[e] : 0.0,
                                                    mi * mj / (mi + mj), dt);
        pairs_.touching[e] = 1;
        pairs_.sliding[e] = f.sliding ? 1 : 0;
        pairs_.overlap[e] = g.overlap;
        pairs_.fn[e] = f.fn;
        pairs_.ft[e] = f.ft;
        pairs_.nx[e] = g.nx;
        pairs_.ny[e] = g.ny;
        pairs_.cx[e] = g.cx;
        pairs_.cy[e] = g.cy;
        stress.add(f.fn, f.ft, g.nx, g.ny, lx, ly, f.sliding, kn);
        // force on j; forces act at the contact point, so normal forces turn ovals
        const double fx = f.fn * g.nx - f.ft * g.ny, fy = f.fn * g.ny + f.ft * g.nx;
        pair_force_[e] = {fx, fy, -(g.cx * fy - g.cy * fx), rjx * fy - rjy * fx};
      }
      stress_chunks_[c] = stress;
    }
  }, 2);
  stress_ = total_stress(stress_chunks_.data(), chunks, cell_);
}

}  // namespace ovallab
