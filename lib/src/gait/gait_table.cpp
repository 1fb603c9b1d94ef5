#include "gait/gait_table.h"

#include <stdexcept>

namespace cheetah {
namespace {
constexpr const char* kNames[] = {"stand", "amble", "walking_trot", "trot",  "running_trot",
                                  "pace",  "bound", "rotary_gallop", "pronk", "custom"};
}  // namespace

const char* gait_name(GaitId id) {
  const int i = static_cast<int>(id);
  return i >= 0 && i <= static_cast<int>(GaitId::kCustom) ? kNames[i] : "custom";
}

const char* GaitDef::name() const { return gait_name(id); }

GaitDef make_gait(GaitId id, double period_s, double switching_phase, const std::vector<double>& offsets) {
  if (offsets.size() > static_cast<std::size_t>(kGaitMaxLegs))
    throw std::invalid_argument("gait: at most " + std::to_string(kGaitMaxLegs) + " legs");
  GaitDef g;
  g.id = id;
  g.period_s = period_s;
  g.switching_phase = switching_phase;
  g.num_legs = static_cast<int>(offsets.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) g.offset[i] = offsets[i];
  return g;
}

const std::vector<GaitDef>& standard_gaits() {
  static const double inf = std::numeric_limits<double>::infinity();
  // Thesis Table 6.1: period T_P, switching phase, offsets FR FL BR BL.
  static const std::vector<GaitDef> table = {
      make_gait(GaitId::kStand, inf, 1.0, {0.5, 0.5, 0.5, 0.5}),
      make_gait(GaitId::kAmble, 0.75, 0.625, {0.0, 0.5, 0.25, 0.75}),
      make_gait(GaitId::kWalkingTrot, 0.6, 0.6, {0.0, 0.5, 0.5, 0.0}),
      make_gait(GaitId::kTrot, 0.5, 0.5, {0.0, 0.5, 0.5, 0.0}),
      make_gait(GaitId::kRunningTrot, 0.5, 0.2, {0.0, 0.5, 0.5, 0.0}),
      make_gait(GaitId::kPace, 0.4, 0.5, {0.0, 0.5, 0.0, 0.5}),
      make_gait(GaitId::kBound, 0.4, 0.4, {0.0, 0.0, 0.5, 0.5}),
      make_gait(GaitId::kRotaryGallop, 0.4, 0.2, {0.0, 0.857, 0.357, 0.5}),
      make_gait(GaitId::kPronk, 0.4, 0.3, {0.0, 0.0, 0.0, 0.0}),
  };
  return table;
}

const GaitDef* find_gait(const std::string& name) {
  for (const auto& g : standard_gaits())
    if (name == g.name()) return &g;
  return nullptr;
}

const GaitDef& standard_gait(GaitId id) {
  const int i = static_cast<int>(id);
  if (i < 0 || i >= static_cast<int>(GaitId::kCustom)) throw std::invalid_argument("standard_gait: not a table gait");
  return standard_gaits()[static_cast<std::size_t>(i)];
}

}  // namespace cheetah
