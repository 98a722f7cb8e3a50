// The energy budget, as Yade's energy tracker keeps it: named terms accumulated where the work
// is done (the cell's boundary work in the step, friction and the dashpot in the contact pass,
// local and global damping in the grain pass), and the stored and kinetic energy as states.
// The residual W - U - K - D is the accuracy measure that needs no reference run.
#pragma once

namespace ovallab {

struct EnergyBudget {
  // accumulated over the run (J)
  double boundary_work_J = 0;   // done by the cell: sum over steps of E : (S_n + S_n+1)/2, S = sum f (x) l
  double friction_J = 0;        // cap times plastic slip at sliding contacts, and tangential springs
                                // released when a contact opens or friction is switched off
  double local_damping_J = 0;   // F_d . v dt of the local mode, v at mid-step
  double dashpot_J = 0;         // (kn delta - fn) vn dt of the contact dashpots
  double global_damping_J = 0;  // c m v^2 dt of the mass-proportional mode
  double initial_J = 0;         // elastic + kinetic when the budget started (a run from a sparse
                                // sample starts from 0)
  // states at the end of the last step (J)
  double elastic_J = 0;         // sum kn delta^2 / 2 + ft^2 / (2 kt) (+ mr^2 / (2 kr), rolling)
  double kinetic_J = 0;         // fluctuating translation and rotation, at the half step
  // accumulated, a rolling law's only: cap times plastic rotation, its dashpot, and rolling
  // springs released when a contact opens (J)
  double rolling_J = 0;

  // the fields every law has, in order (a checkpoint writes them, then the law's own)
  template <class S, class F> static void fields(S& s, F&& f) {
    f(s.boundary_work_J), f(s.friction_J), f(s.local_damping_J), f(s.dashpot_J), f(s.global_damping_J);
    f(s.initial_J), f(s.elastic_J), f(s.kinetic_J);
  }

  double dissipated_J() const { return friction_J + local_damping_J + dashpot_J + global_damping_J + rolling_J; }
  // what the budget does not account for (J): 0 for an exact integrator
  double residual_J() const { return initial_J + boundary_work_J - elastic_J - kinetic_J - dissipated_J(); }
  // the residual as a fraction of the energy put in (initial plus the work)
  double residual_fraction() const {
    const double in = initial_J + boundary_work_J;
    return in > 0 ? residual_J() / in : 0.0;
  }
};

}  // namespace ovallab
