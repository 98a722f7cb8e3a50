// Presets: named sets of scene keys that trade accuracy for speed, measured with ovallab trade
// on the paper's AR 1.43 sample (docs/trade.md). A scene picks one with
// the top-level key `preset`, which fills the keys the file does not give; `--preset` on the
// command line (an override `preset="..."`) sets them over the file's own values.
#pragma once

#include <string>
#include <vector>

namespace ovallab {

struct PresetSetting {
  std::string table;  // "material", "time", ... or a stage type: every stage of that type
  std::string key;
  std::string value;  // TOML
};

struct Preset {
  std::string name, doc;
  std::vector<PresetSetting> settings;
};

const std::vector<Preset>& presets();
const Preset* find_preset(const std::string& name);
// "fast, balanced, paper": for messages and the schema's choices
std::vector<std::string> preset_names();

}  // namespace ovallab
