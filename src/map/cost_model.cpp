#include "map/cost_model.h"

#include <cmath>

namespace lagr::map {

Status read_cost_model_params(Config* cfg, CostModelParams* out, Error* err) {
  static const char* const kKeys[kTerrainClasses] = {"map.cost_super_ground", "map.cost_ground", "map.cost_footline",
                                                     "map.cost_obstacle", "map.cost_super_obstacle"};
  const CostModelParams d;
  Status s = Status::kOk;
  for (int k = 0; k < kTerrainClasses; ++k) {
    int v = 0;
    if ((s = cfg->get_int(kKeys[k], d.class_cost[k], kCostMinTraversable, kCostMaxTraversable, &v, err)) != Status::kOk)
      return s;
    out->class_cost[k] = static_cast<uint8_t>(v);
  }
  if ((s = cfg->get_double("map.stereo_weight", d.stereo_weight, 0.0, 64.0, &out->stereo_weight, err)) != Status::kOk)
    return s;
  if ((s = cfg->get_double("map.min_mass_obs", d.min_mass_obs, 0.0, 255.0, &out->min_mass_obs, err)) != Status::kOk)
    return s;
  if ((s = cfg->get_double("map.lethal_fraction", d.lethal_fraction, 0.0, 1.0, &out->lethal_fraction, err)) !=
      Status::kOk)
    return s;
  return cfg->get_bool("map.obstacle_lethal", d.obstacle_lethal, &out->obstacle_lethal, err);
}

Status make_cost_model(const CostModelParams& p, CostModel* out, Error* err) {
  for (int k = 0; k < kTerrainClasses; ++k) {
    if (p.class_cost[k] < kCostMinTraversable || p.class_cost[k] > kCostMaxTraversable) {
      return fail(err, Status::kInvalidArgument, "map: class %d cost %d must be in [1, 254] (0 and 255 are sentinels)",
                  k, p.class_cost[k]);
    }
    out->class_cost[k] = p.class_cost[k];
  }
  if (!(p.stereo_weight >= 0 && p.stereo_weight <= 64) || !(p.min_mass_obs >= 0 && p.min_mass_obs <= 255) ||
      !(p.lethal_fraction > 0 && p.lethal_fraction <= 1)) {
    return fail(err, Status::kInvalidArgument,
                "map: stereo_weight %g (0..64), min_mass_obs %g (0..255) or lethal_fraction %g (0..1] out of range",
                p.stereo_weight, p.min_mass_obs, p.lethal_fraction);
  }
  out->stereo_weight_q8 = static_cast<uint32_t>(std::lround(p.stereo_weight * 256));
  out->min_mass_q8 = static_cast<uint64_t>(std::lround(p.min_mass_obs * 256));
  out->lethal_fraction_q8 = static_cast<uint32_t>(std::lround(p.lethal_fraction * 256));
  out->obstacle_lethal = p.obstacle_lethal;
  return Status::kOk;
}

uint8_t traversal_cost(const CostModel& m, const uint16_t classifier_q8[kTerrainClasses],
                       const uint16_t stereo_q8[kTerrainClasses], uint32_t age_q16) {
  // Blended histogram in Q16.16 observations: classifier << 8 plus stereo * weight_q8.
  uint64_t h[kTerrainClasses];
  uint64_t mass = 0;
  for (int k = 0; k < kTerrainClasses; ++k) {
    h[k] = (static_cast<uint64_t>(classifier_q8[k]) << 8) + static_cast<uint64_t>(stereo_q8[k]) * m.stereo_weight_q8;
    mass += h[k];
  }
  if (mass == 0) return kCostUnknown;
  // Aged mass against the threshold, both Q16.16: (mass * age_q16) >> 16 vs min_mass_q8 << 8.
  if (((mass * age_q16) >> 16) < (m.min_mass_q8 << 8) || (m.min_mass_q8 == 0 && age_q16 == 0)) return kCostUnknown;
  const uint64_t lethal = m.obstacle_lethal ? h[kObstacle] + h[kSuperObstacle] : h[kSuperObstacle];
  if (lethal * 256 >= static_cast<uint64_t>(m.lethal_fraction_q8) * mass) return kCostLethal;
  uint64_t weighted = 0;
  for (int k = 0; k < kTerrainClasses; ++k) weighted += h[k] * m.class_cost[k];
  uint64_t cost = (weighted + mass / 2) / mass;
  if (cost < kCostMinTraversable) cost = kCostMinTraversable;
  if (cost > kCostMaxTraversable) cost = kCostMaxTraversable;
  return static_cast<uint8_t>(cost);
}

}  // namespace lagr::map
