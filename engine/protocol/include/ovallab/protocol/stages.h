// The stage kinds: each is one struct with its own header and source under stages/ (see
// stage_kind.h for what a kind owns), registered here once. The order is that of the scene
// table and of the kind's index in checkpoints: a new kind goes at the end.
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "ovallab/protocol/stages/compression.h"
#include "ovallab/protocol/stages/constant_volume.h"
#include "ovallab/protocol/stages/cyclic_shear.h"
#include "ovallab/protocol/stages/simple_shear.h"
#include "ovallab/protocol/stages/stress_cycles.h"

namespace ovallab {

template <class... Kinds> struct StageKindList {
  using Params = std::variant<Kinds...>;               // a stage's kind and parameters
  using States = std::variant<typename Kinds::State...>;  // its checkpointed state
  // f(Kind{}) for each kind, in order
  template <class F> static void for_each(F&& f) { (f(Kinds{}), ...); }
};

using StageKinds = StageKindList<CompressionStage, CyclicShearStage, ConstantVolumeStage, StressCyclesStage, SimpleShearStage>;

using StageParams = StageKinds::Params;
using StageState = StageKinds::States;

// the index of kind K in StageParams (and of its State in StageState)
template <class K, class V> struct KindIndex;
template <class K, class... Ts> struct KindIndex<K, std::variant<Ts...>> {
  static constexpr std::size_t value = [] {
    std::size_t i = 0;
    ((std::is_same_v<K, Ts> ? false : (++i, true)) && ...);
    return i;
  }();
};
template <class K> constexpr std::size_t kind_index_v = KindIndex<K, StageParams>::value;

// kind K's state in a StageState that holds it
template <class K> typename K::State& state_of(StageState& s) { return std::get<kind_index_v<K>>(s); }
template <class K> const typename K::State& state_of(const StageState& s) { return std::get<kind_index_v<K>>(s); }

// the parameters of the kind named `type` in scene files, with their defaults; false if none is
inline bool make_stage_params(const std::string& type, StageParams& out) {
  bool found = false;
  StageKinds::for_each([&](auto k) {
    if (!found && type == decltype(k)::kType) out = k, found = true;
  });
  return found;
}

// the fresh state of the stage kind held by `params` (by index: two kinds may share a State)
template <std::size_t I = 0> StageState fresh_stage_state(const StageParams& params) {
  if constexpr (I + 1 < std::variant_size_v<StageParams>)
    if (params.index() != I) return fresh_stage_state<I + 1>(params);
  return StageState(std::in_place_index<I>);
}

// the fresh state of the kind at `index` (a checkpoint's); false for an index no kind has
template <std::size_t I = 0> bool stage_state_at(std::size_t index, StageState& out) {
  if constexpr (I < std::variant_size_v<StageState>) {
    if (index == I) {
      out.template emplace<I>();
      return true;
    }
    return stage_state_at<I + 1>(index, out);
  }
  return false;
}

}  // namespace ovallab
