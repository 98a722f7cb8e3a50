// Candidate pairs (a Verlet list with skin) with their contact history and the results of
// the last force evaluation, in flat arrays keyed by pair (i < j).
#pragma once

#include <cstdint>
#include <vector>

namespace ovallab {

constexpr std::uint8_t kNoArcs = 0xFF;  // no remembered arc pair

// What a contact remembers from step to step, the one record that the carry-over at a
// rebuild, resize and the checkpoint all use. Stored field by field in PairList (the force
// loop streams each array); for_each_history_array lists them once.
struct PairHistory {
  double ft = 0;               // tangential force along the current tangent (N)
  double mr = 0;               // a rolling law's spring: the rolling moment on i (N m)
  std::uint8_t touching = 0;   // in contact at the last evaluation
  std::uint8_t sliding = 0;
  std::uint8_t arcs = kNoArcs; // the arc pair of the last contact (4 * arc of i + arc of j)
};

struct PairList {
  // pair identity: grain i, grain j and the image shift of j in unwrapped fractional
  // coordinates, fixed between builds
  std::vector<std::int32_t> i, j, kx, ky;
  // contact history: it survives rebuilds by pair id; a contact that opens forgets it
  std::vector<double> ft;              // tangential force along the current tangent (N)
  // the contact law's own springs (contact_law.h: kSprings): a rolling law's moment on i (N m),
  // empty for a law without it
  std::vector<double> mr;
  bool rolling = false;                // the law keeps mr
  std::vector<std::uint8_t> touching;  // in contact at the last evaluation
  std::vector<std::uint8_t> sliding;
  // the arc pair of the last contact (4 * arc of i + arc of j), a hint that saves the
  // narrow phase its search; 0xFF: none
  std::vector<std::uint8_t> arcs;
  // the last evaluation (valid where touching)
  std::vector<double> overlap, fn, nx, ny;
  std::vector<double> cx, cy;          // contact point relative to the centre of i (m)
  std::vector<double> lx, ly;          // branch vector, centre of i to image of j (m)
  // gather lists. Pairs are sorted by i, so grain p is i of the pairs [i_start[p],
  // i_start[p+1]); it is j of the pairs j_pairs[j_start[p] .. j_start[p+1]), in increasing
  // order. Those all have i < p and come before the first, so the j list then the i range
  // visits p's pairs in increasing pair order: a fixed order of summation.
  std::vector<std::int32_t> i_start, j_start, j_pairs;

  std::size_t size() const { return i.size(); }
  void resize(std::size_t n);

  PairHistory history(std::size_t e) const { return {ft[e], rolling ? mr[e] : 0.0, touching[e], sliding[e], arcs[e]}; }
  void set_history(std::size_t e, const PairHistory& h) {
    ft[e] = h.ft;
    if (rolling) mr[e] = h.mr;
    touching[e] = h.touching;
    sliding[e] = h.sliding;
    arcs[e] = h.arcs;
  }
  // the springs a law keeps: the tangential force, and the rolling moment for a rolling law
  int springs() const { return rolling ? 2 : 1; }
  // f(array, value a new entry starts with) for each array of the history, in record order;
  // static so that one list serves a const list (writing) and a mutable one (reading)
  template <class List, class F> static void for_each_history_array(List& l, F&& f) {
    const PairHistory fresh;
    f(l.ft, fresh.ft);
    if (l.rolling) f(l.mr, fresh.mr);
    f(l.touching, fresh.touching);
    f(l.sliding, fresh.sliding);
    f(l.arcs, fresh.arcs);
  }
  // the arrays of the last evaluation, rewritten by every force pass
  template <class List, class F> static void for_each_result_array(List& l, F&& f) {
    for (auto* v : {&l.overlap, &l.fn, &l.nx, &l.ny, &l.cx, &l.cy, &l.lx, &l.ly}) f(*v);
  }
  // the identity and gather arrays, fixed between builds
  template <class List, class F> static void for_each_index_array(List& l, F&& f) {
    for (auto* v : {&l.i, &l.j, &l.kx, &l.ky, &l.i_start, &l.j_start, &l.j_pairs}) f(*v);
  }
};

}  // namespace ovallab
