#include "gait/gait_table.h"

namespace cheetah {

const std::vector<GaitDef>& standard_gaits() {
  static const double inf = std::numeric_limits<double>::infinity();
  // Thesis Table 6.1: name, period T_P, switching phase, offsets FR FL BR BL.
  static const std::vector<GaitDef> table = {
      {"stand", inf, 1.0, {0.5, 0.5, 0.5, 0.5}},
      {"amble", 0.75, 0.625, {0.0, 0.5, 0.25, 0.75}},
      {"walking_trot", 0.6, 0.6, {0.0, 0.5, 0.5, 0.0}},
      {"trot", 0.5, 0.5, {0.0, 0.5, 0.5, 0.0}},
      {"running_trot", 0.5, 0.2, {0.0, 0.5, 0.5, 0.0}},
      {"pace", 0.4, 0.5, {0.0, 0.5, 0.0, 0.5}},
      {"bound", 0.4, 0.4, {0.0, 0.0, 0.5, 0.5}},
      {"rotary_gallop", 0.4, 0.2, {0.0, 0.857, 0.357, 0.5}},
      {"pronk", 0.4, 0.3, {0.0, 0.0, 0.0, 0.0}},
  };
  return table;
}

const GaitDef* find_gait(const std::string& name) {
  for (const auto& g : standard_gaits())
    if (g.name == name) return &g;
  return nullptr;
}

}  // namespace cheetah
