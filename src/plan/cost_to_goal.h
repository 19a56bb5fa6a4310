// Long-range planning: cost-to-goal over the hyperbolic polar map, by Dijkstra.
//
// Graph. A node per map cell (ring-major: ring * bins + bin, as PolarMap stores them). Each cell
// links to its 8 geometric neighbours in the grid: the bins either side in its ring (bearing wraps
// round), and the same and adjacent bins of the rings inside and outside it. Ring 0's cells all
// touch the map centre, so they also link to one another across it. An edge costs the distance
// between the two cells' centres (metres, map frame) times the mean of the two cells' traversal
// factors:
//     factor(cost) = 1 + cost / cost_scale          for a known cell (map cost 1..254)
//                    unknown_factor                 for an unknown cell (map cost 0)
//                    none: the cell is impassable   for a lethal cell (map cost 255), when
//                                                   lethal_penalty_m is 0
// so the result is a distance in metres weighted by how bad the terrain looks; unknown terrain
// is assumed traversable, somewhat worse than seen ground.
// With lethal_penalty_m > 0 a lethal cell is passable at a price: entering it costs that many
// metres on top of its length at unknown_factor. Why: far cells are metres (up to tens of metres)
// deep and their verdict is the classifier's belief that something in them blocks; in a wood a
// few arcs of "tree" across the view close every route, the robot's own cell becomes unreachable
// and the goal's gradient is gone. Charging per cell entered (not per metre) prices a lethal cell
// like a detour round what is in it: a band of fine near cells (stereo, 0.25 m) costs many
// penalties, one deep far cell costs one, and any opening is still preferred. The short-range
// grid, not this map, is what keeps the robot out of real obstacles.
// Within grid_reach_m of the map centre (the robot) lethal cells count as unknown, or as known
// cells of near_lethal_cost when that is set, in the copy of the map the result keeps too: there
// the short-range grid, which sees heights at 0.1 m, decides, and a stray "obstacle" window label
// must not throw the goal's gradient about under the robot.
// Beyond far_lethal_from_m lethal cells count as known cells of far_lethal_cost: cells there are
// tens of metres deep, their verdicts the classifier's guesses, and a ring of them round a far
// goal would otherwise leave the whole map without a route (Dijkstra settles a handful of cells).
// Walls are inflated by the robot's size: every other cell whose centre lies within inflate_m of
// a lethal cell's centre is lethal too (a gap the robot cannot pass closes; within grid_reach_m
// and beyond far_lethal_from_m it takes those costs instead), and within clearance_m it costs at
// least clearance_cost (a route that grazes a wall would pull the short range into it). Only the
// rings whose cells are closer together than clearance_m need it; the map's own lethal cells are
// the sources, so a wall the grid's reach softens keeps its inflation.
// With inflate_unseen_only, a wall grows into unknown cells only: a cell the cameras saw as
// ground keeps its cost (at least clearance_cost) however near a wall it lies. Why: the stereo
// supervisor places a scrub face's foot a metre short now and then, and a single such "obstacle"
// cell on a trail's margin, grown by 0.4 m, cut a 1.8 m trail (wooded-path's left bend, the map
// of `lagr run --trace 3`); the gaps between a speckled wall's cells, which the growth is for,
// are unseen ground.
//
// Unknown like what is seen. With unknown_like_seen_cells > 0 an unknown cell's factor is not the
// fixed unknown_factor but the mean factor of the known cells of its ring, widened ring by ring
// either side until it holds at least that many (lethal cells counted at far_lethal_cost), never
// below unknown_factor; rings that cannot gather that many keep unknown_factor. Why: far out the
// classifier sees mostly trunks in a wood, and with unseen ground cheap every route swung out to
// where the cameras had not looked (random:4, a straight trail: the cost at the robot went 258 ->
// 810 in 25 s as the map filled, and the routes ran 15-20 m either side of the trail). Unseen
// ground is guessed to be like the seen ground at that range; seen ground that is cheaper than
// that still wins. The factors used are kept in the result (unknown_factor[ring]).
//
// Hysteresis. Two routes of nearly equal cost (round either end of a wall) make the field's
// gradient flip from frame to frame as a few cells change, and the robot turns back and forth
// between them. favour() marks the cells along the last route (walk_route) and their neighbours
// for the next solve, where an edge between two marked cells costs (1 - route_discount) of its
// price: the last choice stands until another is route_discount cheaper.
//
// Sources. A goal on the map seeds its cell with the goal's distance from the cell centre. A goal
// beyond the map's outer edge is reached past the edge by a straight line (the paper's planner):
// every outer-ring cell is seeded with its centre's straight-line distance to the goal times
// outside_factor. Lethal cells are never seeded, except the goal's own cell, which counts as
// unknown (the waypoint is where the mission says; a far cell is tens of metres deep).
//
// Read-out: cost_at(x, y) of a map-frame point is the least, over the point's cell and its
// neighbours, of the cell's cost-to-goal plus the point's distance from that cell's centre times
// the point cell's factor: continuous across cell edges, exact at cell centres. Unreachable:
// kUnreachable.
//
// Memory: init() allocates the graph and the queue for one geometry; solve() never allocates.
// The result lives in a caller's CostToGoalResult (so a planner thread can publish it).
#pragma once

#include <cstdint>

#include "core/status.h"
#include "map/cost_model.h"
#include "map/polar_geometry.h"
#include "map/polar_tables.h"

namespace lagr::plan {

struct CostToGoalParams {
  float cost_scale = 32.0f;      // map cost units per extra unit of traversal factor
  float unknown_factor = 1.5f;   // traversal factor of an unknown cell
  float outside_factor = 1.0f;   // past the map edge: free straight line to the goal
  float lethal_penalty_m = 0.0f; // cost of entering a lethal cell (see above); 0: impassable
  float grid_reach_m = 0.0f;     // lethal cells of the rings inside this range count as unknown
  float near_lethal_cost = 0.0f; // ...or, when > 0, as a known cell of this map cost (1..254)
  float far_lethal_from_m = 0.0f;  // lethal cells of the rings beyond this range (0: none)...
  float far_lethal_cost = 254.0f;  // ...count as known cells of this map cost (1..254)
  float inflate_m = 0.0f;        // cells whose centre is this close to a lethal cell's are lethal too
  float clearance_m = 0.0f;      // cells whose centre is this close to a lethal cell's...
  float clearance_cost = 0.0f;   // ...cost at least this much (0: no clearance)
  bool inflate_unseen_only = false;  // walls grow into unknown cells only (see above)
  float route_discount = 0.0f;   // the favoured route's edges cost this much less (0..0.5)
  int unknown_like_seen_cells = 0;  // see "Unknown like what is seen" (0: unknown_factor everywhere)
};

// A point of a route down the cost-to-goal (map frame) and the cost there.
struct RoutePoint {
  float x_m, y_m, cost_m;
};

constexpr float kUnreachable = 3.0e38f;
constexpr int kCellNeighbours = 8;

// Cost-to-goal of every cell, with the frame it was computed in.
struct CostToGoalResult {
  uint64_t t_us = 0;             // the map time it was solved at
  double centre_x_m = 0, centre_y_m = 0;  // the map centre (map frame) its cells are about
  double goal_x_m = 0, goal_y_m = 0;
  bool goal_on_map = false;
  int cells = 0;
  float* cost_m = nullptr;       // [cells]: weighted metres to the goal, kUnreachable where none
  uint8_t* map_cost = nullptr;   // [cells]: the map's traversal cost it was solved on
  int settled = 0;               // cells Dijkstra settled
  float unknown_factor[map::kMaxRings] = {};  // per ring: the factor an unknown cell was solved at
};

class CostToGoal {
 public:
  CostToGoal() = default;
  ~CostToGoal();
  CostToGoal(const CostToGoal&) = delete;
  CostToGoal& operator=(const CostToGoal&) = delete;

  // @retval kOk, kInvalidArgument (params, init twice), kOutOfMemory
  Status init(const map::PolarGeometry& geometry, const CostToGoalParams& params, Error* err);
  // Allocates a result's arrays for this geometry (start-up).
  // @retval kOk, kOutOfMemory
  Status allocate(CostToGoalResult* out, Error* err) const;
  static void release(CostToGoalResult* r);

  // Solves on map_cost (rings * bins bytes, PolarMap::cost_grid) for a goal at map-frame (gx, gy)
  // with the map centred at (cx, cy).
  // @retval kOk, kInvalidArgument (non-finite goal or centre, result not allocated),
  //         kNoData (no cell can reach the goal: every source is lethal)
  Status solve(const uint8_t* map_cost, double centre_x_m, double centre_y_m, double goal_x_m, double goal_y_m,
               uint64_t t_us, CostToGoalResult* out, Error* err);

  // See the header: the cost-to-goal of a map-frame point, or kUnreachable (off the map, lethal).
  float cost_at(const CostToGoalResult& r, double x_m, double y_m) const;
  // Walks down the field from (x, y) in step_m steps (to the least of 32 points round), until the
  // cost stops falling or max_points are written to out. Returns the points written; *stuck
  // (optional) is set when it stopped where the cost does not fall and the goal is not within a step.
  // A point with no route writes nothing.
  int walk_route(const CostToGoalResult& r, double x_m, double y_m, double step_m, RoutePoint* out, int max_points,
                 bool* stuck) const;
  // Marks the cells of the points (and their neighbours), on a map centred at (cx, cy), as the
  // favoured route of the next solve() (route_discount). The marks last for one solve.
  void favour(double centre_x_m, double centre_y_m, const RoutePoint* points, int n);
  // Traversal factor of a map cost (0: impassable, a lethal cell when lethal_penalty_m is 0), an
  // unknown cell at unknown_factor.
  float factor(uint8_t cost) const;
  // The factor a result's cell was solved at (its ring's unknown factor for an unknown cell).
  float factor_in(const CostToGoalResult& r, int cell) const {
    const uint8_t cost = r.map_cost[cell];
    return cost == map::kCostUnknown ? r.unknown_factor[cell / bins_] : factor(cost);
  }
  // What entering a cell of this cost adds (lethal_penalty_m for a lethal cell, else 0).
  float entry_m(uint8_t cost) const { return cost == map::kCostLethal ? p_.lethal_penalty_m : 0.0f; }

  // The graph, for tests and pictures.
  int cell_count() const { return rings_ * bins_; }
  int rings() const { return rings_; }
  int bins() const { return bins_; }
  // Centre of a cell relative to the map centre (m, map frame).
  float cell_dx_m(int cell) const { return cx_[cell]; }
  float cell_dy_m(int cell) const { return cy_[cell]; }
  // Up to kCellNeighbours neighbour cells (-1 for none), and the centre-to-centre distance to each.
  const int32_t* neighbours(int cell) const { return nbr_ + static_cast<size_t>(cell) * kCellNeighbours; }
  const float* neighbour_distance_m(int cell) const { return nbr_d_ + static_cast<size_t>(cell) * kCellNeighbours; }
  const map::PolarTables& tables() const { return tables_; }
  int cell_of_point(const CostToGoalResult& r, double x_m, double y_m) const;

 private:
  uint8_t lethal_as(int cell) const;
  void inflate_walls(const uint8_t* map_cost, uint8_t* out) const;
  void guess_unknown(CostToGoalResult* out) const;  // out->unknown_factor from out->map_cost
  void forget_favour();  // the marks last one solve, whichever way it ends
  void heap_push_or_decrease(int cell, float key);
  int heap_pop();
  void sift_up(int pos);
  void sift_down(int pos);

  CostToGoalParams p_;
  map::PolarGeometry geometry_;
  map::PolarTables tables_;
  int rings_ = 0, bins_ = 0;
  int near_cells_ = 0;  // the cells of the rings inside grid_reach_m (ring-major: the first ones)
  float* cx_ = nullptr;
  float* cy_ = nullptr;
  int32_t* nbr_ = nullptr;
  float* nbr_d_ = nullptr;
  // Indexed binary heap.
  int32_t* heap_ = nullptr;
  int32_t* pos_ = nullptr;  // position of a cell in heap_, -1 when not in it
  float* key_ = nullptr;
  uint8_t* done_ = nullptr;
  uint8_t* favoured_ = nullptr;  // [cells]: on the route favoured by the next solve
  float* f_ = nullptr;           // [cells]: each cell's factor in the solve under way
  bool any_favoured_ = false;
  int heap_size_ = 0;
  int clearance_rings_ = 0;      // rings whose cells are small enough to need a clearance
  int far_cells_from_ = 0;       // the first cell of the rings beyond far_lethal_from_m (cell_count(): none)
};

}  // namespace lagr::plan
