// The traversal cost the planner reads for each map cell.
//
// A cell holds two histograms over the five terrain classes (super-ground, ground, footline,
// obstacle, super-obstacle): the long-range classifier's energies and the short-range stereo
// labels, both Q8.8 (256 = one observation at full confidence). The cost model:
//   1. Blend: h_k = classifier_k + stereo_weight * stereo_k. Stereo is the supervisor the classifier
//      learns from, so where both saw a cell, stereo dominates.
//   2. Unknown: if the blended mass sum_k h_k, aged to now, is below min_mass observations, the cell
//      is kCostUnknown (0). The planner decides what unknown costs; the map does not guess.
//   3. Lethal: if the super-obstacle share h_4 / sum_k h_k reaches lethal_fraction, the cell is
//      kCostLethal (255): never drive through it. Obstacle evidence (h_3) counts toward the
//      lethal share too only with obstacle_lethal; otherwise it counts toward the cost (step 4),
//      at cost_obstacle. Why: "obstacle" is the supervisor's window with an obstacle not filling
//      it, a mixed window, and far out a window is 3-5 m of ground wide: on a trail narrower than
//      that between scrub walls (wooded-path's 1.8 m) the windows on the trail are "obstacle" and
//      those on the scrub "super-obstacle". With both lethal the trail was lethal at 30 % of its
//      samples at 20-40 m and never seen open (`reference_path_in_map`, first 20 s); with
//      obstacle dear it is lethal at 0-5 %, a dear channel between lethal walls. Near the robot the
//      short-range grid, at 0.1 m, decides what a mixed window holds.
//   4. Otherwise the expected class cost sum_k h_k c_k / sum_k h_k, rounded and clamped to [1, 254],
//      with c_k = class_cost[k] (defaults 1, 8, 64, 254, 254): a mixed cell costs in proportion to
//      how obstacle-like its evidence is.
// Ageing scales both histograms alike, so it changes only step 2, never the class proportions.
#pragma once

#include <cstdint>

#include "core/config.h"
#include "core/status.h"
#include "msg/terrain.h"

namespace lagr::map {

// The five classes are the stereo supervisor's (msg/terrain.h).
constexpr int kTerrainClasses = msg::kTerrainClassCount;
using msg::TerrainClass;
using msg::kSuperGround;
using msg::kGround;
using msg::kFootline;
using msg::kObstacle;
using msg::kSuperObstacle;

constexpr uint8_t kCostUnknown = 0;
constexpr uint8_t kCostLethal = 255;
constexpr uint8_t kCostMinTraversable = 1;
constexpr uint8_t kCostMaxTraversable = 254;

struct CostModelParams {
  uint8_t class_cost[kTerrainClasses] = {1, 8, 64, 254, 254};  // [map] cost_super_ground ... cost_super_obstacle
  double stereo_weight = 4.0;                                  // [map] stereo_weight
  double min_mass_obs = 0.5;                                   // [map] min_mass_obs
  double lethal_fraction = 0.5;                                // [map] lethal_fraction
  bool obstacle_lethal = false;                                // [map] obstacle_lethal
};

// The parameters in the fixed-point form traversal_cost() uses.
struct CostModel {
  uint32_t class_cost[kTerrainClasses] = {};
  uint32_t stereo_weight_q8 = 0;
  uint64_t min_mass_q8 = 0;
  uint32_t lethal_fraction_q8 = 0;
  bool obstacle_lethal = false;
};

// @retval kOk, kBadFormat, kInvalidArgument (see Config getters)
Status read_cost_model_params(Config* cfg, CostModelParams* out, Error* err);
// @retval kOk, kInvalidArgument (a class cost of 0 or 255, which are the sentinels; a weight or
//         fraction out of range)
Status make_cost_model(const CostModelParams& p, CostModel* out, Error* err);

// age_q16: the ageing factor since the histograms were last aged (65536 = none).
uint8_t traversal_cost(const CostModel& m, const uint16_t classifier_q8[kTerrainClasses],
                       const uint16_t stereo_q8[kTerrainClasses], uint32_t age_q16);

}  // namespace lagr::map
