#include "ovallab/protocol/presets.h"

namespace ovallab {

const std::vector<Preset>& presets() {
  // measured in bench/trade_ar143.sh (docs/trade.md). The time step is no
  // lever here: the shear is strain per step, so a larger dt only raises the strain rate
  // (errors within the seed scatter up to 0.8 of critical, at the same cost)
  static const std::vector<Preset> p = {
      {"paper", "the paper's settings: 2e-7 axial strain per step in shear", {{"cyclic_shear", "strain_increment", "2e-7"}}},
      {"balanced", "5e-7 strain per step: 2.4x fewer shear steps; q/p and Z within the seed scatter (q/p at the noise floor)", {{"cyclic_shear", "strain_increment", "5e-7"}}},
      {"fast", "1e-6 strain per step: 4.9x fewer shear steps; q/p within the seed scatter, Z at the reversals twice it", {{"cyclic_shear", "strain_increment", "1e-6"}}},
  };
  return p;
}

const Preset* find_preset(const std::string& name) {
  for (const auto& p : presets())
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> preset_names() {
  std::vector<std::string> n;
  for (const auto& p : presets()) n.push_back(p.name);
  return n;
}

}  // namespace ovallab
