// What a contact law declares, in its own file (laws/*.h), for every part of the lab that
// needs it: its name and description, its scene keys (in [material], with range, unit and
// meaning: the schema, `ovallab keys`, `info` and the docs' key table read them from here),
// its history (the doubles it keeps per pair, each with its sign when the pair is seen from
// its other grain: the checkpoint writes the count and the law's name, the tiling and the
// reordering carry them), the energy channels it feeds (the budget's columns), and its
// stiffness (the critical step, the servo's gain, global damping). Its force, energy and
// history update are its kernel, a template over the lanes in the same file. As LAMMPS
// GRANULAR's sub-models (gran_sub_mod_*.cpp): the pass is never edited for a new law.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ovallab/engine/particles.h"

#include "ovallab/engine/damping.h"

namespace ovallab {

// The [material] keys every law may read; a law's own keys are its Params (Material holds
// every law's, material.h).
struct MaterialBase {
  double kn_N_m = 1e8;             // normal contact stiffness (the linear laws')
  double kt_N_m = 1e8;             // tangential contact stiffness (the linear laws')
  double friction = 0.5;           // Coulomb coefficient mu (each stage sets its own)
  double density_kg_m3 = 2650.0;
  double thickness_m = 1.0;        // out-of-plane thickness t
  DampingMode damping = DampingMode::Local;  // see damping.h
  double damping_coefficient = 0.05;  // alpha (local) or zeta (dashpot, global)
  std::string contact_law = "linear";  // a law's kName (laws.h)
};

// A law's scene key: [material] NAME, a double member of the law's Params.
template <class Params> struct LawKey {
  const char* name;
  double Params::*member;
  double lo, hi;
  const char* unit;
  const char* doc;
};

// One double of a law's per-pair history.
struct HistorySlot {
  const char* name;  // "ft": the tangential force along t (N)
  // its sign when the pair is seen from its other grain (i and j swapped: n and t turn round):
  // +1 for the tangential force (the force on j along t is the force on i along -t), -1 for a
  // moment "on i"
  int swap_sign;
  const char* unit;
};

// The budget's dissipation channels a law can feed (EnergyBudget; series columns friction_J,
// dashpot_J, rolling_J)
enum EnergyChannel : unsigned { kFriction = 1u, kDashpot = 2u, kRolling = 4u };

// The largest history a law may keep per pair (doubles)
inline constexpr int kMaxHistory = 4;

// The stiffness a law gives a grain (a law's `stiffness(material, params, grain)`): for the
// critical step, the translation's and the rotation's through a force at the grain's tip
// (N m / rad); the normal stiffness, at the first grain, sets the global damping's rate.
struct LawStiffness {
  double normal_N_m = 0;
  double translation_N_m = 0;
  double rotation_N_m_rad = 0;
};

// A law registers itself in its file: template <> struct LawSlot<K> { using type = TheLaw; };
// with K the next free number (two laws with one K do not compile); laws.h includes the files
// and lists the slots in order.
template <int K> struct LawSlot;

// What the engine and the protocol ask of a law at run time (laws.h builds one per law)
struct LawInfo {
  const char* name;
  const char* description;
  int history;                     // doubles per pair
  const HistorySlot* slots;        // history of them
  unsigned channels;               // EnergyChannel bits
  std::size_t keys;                // its own [material] keys
};

}  // namespace ovallab
