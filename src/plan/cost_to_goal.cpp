#include "plan/cost_to_goal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>

#include "map/cost_model.h"

namespace lagr::plan {
namespace {

constexpr double kTwoPi = 6.283185307179586;

float hypotf2(double dx, double dy) { return static_cast<float>(std::sqrt(dx * dx + dy * dy)); }

}  // namespace

CostToGoal::~CostToGoal() {
  std::free(cx_);
  std::free(cy_);
  std::free(nbr_);
  std::free(nbr_d_);
  std::free(heap_);
  std::free(pos_);
  std::free(key_);
  std::free(done_);
  std::free(favoured_);
  std::free(f_);
}

Status CostToGoal::init(const map::PolarGeometry& g, const CostToGoalParams& p, Error* err) {
  if (cx_ != nullptr) return fail(err, Status::kInvalidArgument, "cost to goal: init called twice");
  if (!(p.cost_scale > 0) || !std::isfinite(p.cost_scale))
    return fail(err, Status::kInvalidArgument, "cost to goal: cost_scale = %g must be > 0", p.cost_scale);
  if (!(p.unknown_factor >= 1.0f && p.unknown_factor <= 100.0f))
    return fail(err, Status::kInvalidArgument, "cost to goal: unknown_factor = %g is outside [1, 100]", p.unknown_factor);
  if (!(p.outside_factor >= 1.0f && p.outside_factor <= 100.0f))
    return fail(err, Status::kInvalidArgument, "cost to goal: outside_factor = %g is outside [1, 100]", p.outside_factor);
  if (!(p.lethal_penalty_m >= 0.0f && p.lethal_penalty_m <= 1000.0f))
    return fail(err, Status::kInvalidArgument, "cost to goal: lethal_penalty_m = %g is outside [0, 1000]",
                p.lethal_penalty_m);
  if (!(p.grid_reach_m >= 0.0f && p.grid_reach_m <= 50.0f))
    return fail(err, Status::kInvalidArgument, "cost to goal: grid_reach_m = %g is outside [0, 50]", p.grid_reach_m);
  if (!(p.near_lethal_cost == 0.0f || (p.near_lethal_cost >= 1.0f && p.near_lethal_cost <= 254.0f)) ||
      !(p.clearance_cost == 0.0f || (p.clearance_cost >= 1.0f && p.clearance_cost <= 254.0f)) ||
      !(p.clearance_m >= 0.0f && p.clearance_m <= 5.0f) || !(p.inflate_m >= 0.0f && p.inflate_m <= p.clearance_m) ||
      !(p.far_lethal_from_m >= 0.0f) || !(p.far_lethal_cost >= 1.0f && p.far_lethal_cost <= 254.0f) ||
      !(p.route_discount >= 0.0f && p.route_discount <= 0.5f))
    return fail(err, Status::kInvalidArgument,
                "cost to goal: near_lethal_cost %g, clearance_cost %g or far_lethal_cost %g not in [1, 254] (0 "
                "allowed for the first two), or inflate_m %g, clearance_m %g not 0 <= inflate_m <= clearance_m <= 5, "
                "or far_lethal_from_m %g < 0, or route_discount %g not in [0, 0.5]",
                p.near_lethal_cost, p.clearance_cost, p.far_lethal_cost, p.inflate_m, p.clearance_m,
                p.far_lethal_from_m, p.route_discount);
  if (p.unknown_like_seen_cells < 0)
    return fail(err, Status::kInvalidArgument, "cost to goal: unknown_like_seen_cells = %d must be >= 0",
                p.unknown_like_seen_cells);
  Status s = map::build_polar_tables(g, &tables_, err);
  if (s != Status::kOk) return s;
  p_ = p;
  geometry_ = g;
  rings_ = g.rings;
  bins_ = g.params.bearing_bins;
  const size_t n = static_cast<size_t>(rings_) * bins_;
  cx_ = static_cast<float*>(std::malloc(n * sizeof(float)));
  cy_ = static_cast<float*>(std::malloc(n * sizeof(float)));
  nbr_ = static_cast<int32_t*>(std::malloc(n * kCellNeighbours * sizeof(int32_t)));
  nbr_d_ = static_cast<float*>(std::malloc(n * kCellNeighbours * sizeof(float)));
  heap_ = static_cast<int32_t*>(std::malloc(n * sizeof(int32_t)));
  pos_ = static_cast<int32_t*>(std::malloc(n * sizeof(int32_t)));
  key_ = static_cast<float*>(std::malloc(n * sizeof(float)));
  done_ = static_cast<uint8_t*>(std::malloc(n));
  favoured_ = static_cast<uint8_t*>(std::calloc(n, 1));
  f_ = static_cast<float*>(std::malloc(n * sizeof(float)));
  if (!cx_ || !cy_ || !nbr_ || !nbr_d_ || !heap_ || !pos_ || !key_ || !done_ || !favoured_ || !f_)
    return fail(err, Status::kOutOfMemory, "cost to goal: cannot allocate the graph of %zu cells", n);
  int near_rings = 0;
  while (near_rings < rings_ && map::range_of_rho(g, near_rings + 1) <= p.grid_reach_m) ++near_rings;
  near_cells_ = near_rings * bins_;
  int far_ring = rings_;
  if (p.far_lethal_from_m > 0) {
    far_ring = 0;
    while (far_ring < rings_ && map::range_of_rho(g, far_ring) < p.far_lethal_from_m) ++far_ring;
  }
  far_cells_from_ = far_ring * bins_;
  for (int r = 0; r < rings_; ++r) {
    // The centre of ring r's content: its middle in rho (ring 0: half its depth).
    const double range = map::range_of_rho(g, r + 0.5);
    for (int b = 0; b < bins_; ++b) {
      const double a = (b + 0.5) * kTwoPi / bins_;
      cx_[r * bins_ + b] = static_cast<float>(range * std::cos(a));
      cy_[r * bins_ + b] = static_cast<float>(range * std::sin(a));
    }
  }
  for (int r = 0; r < rings_; ++r) {
    for (int b = 0; b < bins_; ++b) {
      const int c = r * bins_ + b;
      int32_t* nb = nbr_ + static_cast<size_t>(c) * kCellNeighbours;
      int k = 0;
      auto bin = [&](int bb) { return ((bb % bins_) + bins_) % bins_; };
      nb[k++] = r * bins_ + bin(b - 1);
      nb[k++] = r * bins_ + bin(b + 1);
      if (r > 0) {
        for (int d = -1; d <= 1; ++d) nb[k++] = (r - 1) * bins_ + bin(b + d);
      } else {
        nb[k++] = bin(b + bins_ / 2);  // across the centre
        nb[k++] = -1;
        nb[k++] = -1;
      }
      if (r + 1 < rings_) {
        for (int d = -1; d <= 1; ++d) nb[k++] = (r + 1) * bins_ + bin(b + d);
      } else {
        for (int d = 0; d < 3; ++d) nb[k++] = -1;
      }
      for (int j = 0; j < kCellNeighbours; ++j) {
        const int o = nb[j];
        nbr_d_[static_cast<size_t>(c) * kCellNeighbours + j] =
            o < 0 ? 0.0f : hypotf2(static_cast<double>(cx_[o]) - cx_[c], static_cast<double>(cy_[o]) - cy_[c]);
      }
    }
  }
  // A clearance reaches another cell only where some neighbour's centre is within it: the rings
  // out to the last such one (beyond, cells are farther apart than the clearance).
  clearance_rings_ = 0;
  if (p.clearance_m > 0 && p.clearance_cost > 0) {
    for (int r = 0; r < rings_; ++r) {
      const float* d = nbr_d_ + static_cast<size_t>(r) * bins_ * kCellNeighbours;
      for (int j = 0; j < kCellNeighbours; ++j)
        if (nbr_[static_cast<size_t>(r) * bins_ * kCellNeighbours + j] >= 0 && d[j] <= p.clearance_m)
          clearance_rings_ = r + 1;
    }
  }
  return Status::kOk;
}

Status CostToGoal::allocate(CostToGoalResult* out, Error* err) const {
  const size_t n = static_cast<size_t>(cell_count());
  out->cells = cell_count();
  out->cost_m = static_cast<float*>(std::malloc(n * sizeof(float)));
  out->map_cost = static_cast<uint8_t*>(std::calloc(n, 1));
  if (out->cost_m == nullptr || out->map_cost == nullptr)
    return fail(err, Status::kOutOfMemory, "cost to goal: cannot allocate a result of %zu cells", n);
  for (size_t i = 0; i < n; ++i) out->cost_m[i] = kUnreachable;
  return Status::kOk;
}

void CostToGoal::release(CostToGoalResult* r) {
  std::free(r->cost_m);
  std::free(r->map_cost);
  r->cost_m = nullptr;
  r->map_cost = nullptr;
  r->cells = 0;
}

// What a lethal cell of the map becomes in the copy the result keeps (cost_to_goal.h): dear
// ground under the robot and far out, a wall in between.
uint8_t CostToGoal::lethal_as(int cell) const {
  if (cell < near_cells_) return p_.near_lethal_cost > 0 ? static_cast<uint8_t>(p_.near_lethal_cost) : map::kCostUnknown;
  if (cell >= far_cells_from_) return static_cast<uint8_t>(p_.far_lethal_cost);
  return map::kCostLethal;
}

// The walls' inflation and clearance (cost_to_goal.h). Each cell ends at the dearest of what the
// lethal cells near it ask for, so the order of the sweep does not matter. Lethal cells are read
// from the map as given, so a wall that the grid's reach softens keeps its inflation.
void CostToGoal::inflate_walls(const uint8_t* map_cost, uint8_t* out) const {
  const uint8_t floor_cost = static_cast<uint8_t>(p_.clearance_cost);
  const float c2 = p_.clearance_m * p_.clearance_m, i2 = p_.inflate_m * p_.inflate_m;
  const double bin_rad = kTwoPi / bins_;
  for (int r = 0; r < clearance_rings_; ++r) {
    const double range = map::range_of_rho(geometry_, r + 0.5);
    int r_lo = r, r_hi = r;
    while (r_lo > 0 && range - map::range_of_rho(geometry_, r_lo - 0.5) <= p_.clearance_m) --r_lo;
    while (r_hi + 1 < rings_ && map::range_of_rho(geometry_, r_hi + 1.5) - range <= p_.clearance_m) ++r_hi;
    for (int r2 = r_lo; r2 <= r_hi; ++r2) {
      // Bins whose centres can lie within the clearance: an arc of clearance_m at the nearer of
      // the two rings (the whole ring near the centre).
      const double rmin = std::min(range, map::range_of_rho(geometry_, r2 + 0.5));
      const double reach = rmin > p_.clearance_m ? std::asin(p_.clearance_m / rmin) : kTwoPi;
      const int span = std::min(bins_ / 2, static_cast<int>(std::ceil(reach / bin_rad)) + 1);
      for (int b = 0; b < bins_; ++b) {
        const int c = r * bins_ + b;
        if (map_cost[c] != map::kCostLethal) continue;
        for (int d = -span; d <= span; ++d) {
          const int o = r2 * bins_ + ((b + d) % bins_ + bins_) % bins_;
          if (out[o] == map::kCostLethal) continue;
          const float dx = cx_[o] - cx_[c], dy = cy_[o] - cy_[c];
          const float d2 = dx * dx + dy * dy;
          const bool grow = d2 <= i2 && !(p_.inflate_unseen_only && map_cost[o] != map::kCostUnknown);
          const uint8_t want = grow ? lethal_as(o) : (d2 <= c2 ? floor_cost : map::kCostUnknown);
          if (want != map::kCostUnknown && (out[o] == map::kCostUnknown || out[o] < want)) out[o] = want;
        }
      }
    }
  }
}

// Per ring, the mean factor of its known cells and those of the rings round it (cost_to_goal.h).
void CostToGoal::guess_unknown(CostToGoalResult* out) const {
  const float fixed = p_.unknown_factor;
  for (int r = 0; r < rings_; ++r) out->unknown_factor[r] = fixed;
  if (p_.unknown_like_seen_cells <= 0) return;
  const float lethal_f = 1.0f + p_.far_lethal_cost / p_.cost_scale;
  float sum[map::kMaxRings];
  int count[map::kMaxRings];
  for (int r = 0; r < rings_; ++r) {
    const uint8_t* c = out->map_cost + static_cast<size_t>(r) * bins_;
    float s = 0;
    int k = 0;
    for (int b = 0; b < bins_; ++b) {
      if (c[b] == map::kCostUnknown) continue;
      s += c[b] == map::kCostLethal ? lethal_f : factor(c[b]);
      ++k;
    }
    sum[r] = s;
    count[r] = k;
  }
  const int need = p_.unknown_like_seen_cells;
  for (int r = 0; r < rings_; ++r) {
    float s = sum[r];
    int k = count[r];
    for (int w = 1; k < need && (r - w >= 0 || r + w < rings_); ++w) {
      if (r - w >= 0) s += sum[r - w], k += count[r - w];
      if (r + w < rings_) s += sum[r + w], k += count[r + w];
    }
    if (k >= need) out->unknown_factor[r] = std::max(fixed, s / static_cast<float>(k));
  }
}

float CostToGoal::factor(uint8_t cost) const {
  if (cost == map::kCostLethal) return p_.lethal_penalty_m > 0 ? p_.unknown_factor : 0.0f;
  if (cost == map::kCostUnknown) return p_.unknown_factor;
  return 1.0f + static_cast<float>(cost) / p_.cost_scale;
}

void CostToGoal::sift_up(int i) {
  const int32_t c = heap_[i];
  const float k = key_[c];
  while (i > 0) {
    const int parent = (i - 1) / 2;
    if (key_[heap_[parent]] <= k) break;
    heap_[i] = heap_[parent];
    pos_[heap_[i]] = i;
    i = parent;
  }
  heap_[i] = c;
  pos_[c] = i;
}

void CostToGoal::sift_down(int i) {
  const int32_t c = heap_[i];
  const float k = key_[c];
  for (;;) {
    int child = 2 * i + 1;
    if (child >= heap_size_) break;
    if (child + 1 < heap_size_ && key_[heap_[child + 1]] < key_[heap_[child]]) ++child;
    if (key_[heap_[child]] >= k) break;
    heap_[i] = heap_[child];
    pos_[heap_[i]] = i;
    i = child;
  }
  heap_[i] = c;
  pos_[c] = i;
}

void CostToGoal::heap_push_or_decrease(int cell, float key) {
  if (pos_[cell] < 0) {
    key_[cell] = key;
    heap_[heap_size_] = cell;
    pos_[cell] = heap_size_;
    ++heap_size_;
    sift_up(heap_size_ - 1);
  } else if (key < key_[cell]) {
    key_[cell] = key;
    sift_up(pos_[cell]);
  }
}

int CostToGoal::heap_pop() {
  const int32_t top = heap_[0];
  pos_[top] = -1;
  --heap_size_;
  if (heap_size_ > 0) {
    heap_[0] = heap_[heap_size_];
    pos_[heap_[0]] = 0;
    sift_down(0);
  }
  return top;
}

int CostToGoal::cell_of_point(const CostToGoalResult& r, double x_m, double y_m) const {
  return map::cell_of_offset(tables_, static_cast<float>(x_m - r.centre_x_m), static_cast<float>(y_m - r.centre_y_m));
}

Status CostToGoal::solve(const uint8_t* map_cost, double centre_x_m, double centre_y_m, double goal_x_m,
                         double goal_y_m, uint64_t t_us, CostToGoalResult* out, Error* err) {
  if (cx_ == nullptr) return fail(err, Status::kInvalidArgument, "cost to goal: not initialised");
  if (out == nullptr || out->cost_m == nullptr || out->map_cost == nullptr || out->cells != cell_count())
    return fail(err, Status::kInvalidArgument, "cost to goal: result not allocated for this geometry");
  if (!std::isfinite(centre_x_m) || !std::isfinite(centre_y_m) || !std::isfinite(goal_x_m) || !std::isfinite(goal_y_m))
    return fail(err, Status::kInvalidArgument, "cost to goal: non-finite goal (%g, %g) or centre (%g, %g)", goal_x_m,
                goal_y_m, centre_x_m, centre_y_m);
  const int n = cell_count();
  out->t_us = t_us;
  out->centre_x_m = centre_x_m;
  out->centre_y_m = centre_y_m;
  out->goal_x_m = goal_x_m;
  out->goal_y_m = goal_y_m;
  for (int i = 0; i < n; ++i) {
    out->map_cost[i] = map_cost[i] == map::kCostLethal ? lethal_as(i) : map_cost[i];
    out->cost_m[i] = kUnreachable;
    pos_[i] = -1;
    done_[i] = 0;
  }
  if (clearance_rings_ > 0) inflate_walls(map_cost, out->map_cost);
  guess_unknown(out);
  for (int i = 0; i < n; ++i) f_[i] = factor_in(*out, i);
  heap_size_ = 0;
  const double gdx = goal_x_m - centre_x_m, gdy = goal_y_m - centre_y_m;
  const int goal_cell = map::cell_of_offset(tables_, static_cast<float>(gdx), static_cast<float>(gdy));
  out->goal_on_map = goal_cell >= 0;
  if (goal_cell >= 0) {
    // The goal is where the mission says: its own cell is never a wall (a far cell is tens of
    // metres deep, and what the classifier saw somewhere in it does not make the waypoint lethal).
    if (out->map_cost[goal_cell] == map::kCostLethal) {
      out->map_cost[goal_cell] = map::kCostUnknown;
      f_[goal_cell] = factor_in(*out, goal_cell);
    }
    const float f = f_[goal_cell];
    heap_push_or_decrease(goal_cell, hypotf2(gdx - cx_[goal_cell], gdy - cy_[goal_cell]) * f);
  } else {
    const int outer = (rings_ - 1) * bins_;
    for (int b = 0; b < bins_; ++b) {
      const int c = outer + b;
      if (factor(map_cost[c]) <= 0) continue;
      heap_push_or_decrease(c, hypotf2(gdx - cx_[c], gdy - cy_[c]) * p_.outside_factor);
    }
  }
  if (heap_size_ == 0) {
    forget_favour();
    out->settled = 0;
    return fail(err, Status::kNoData, "cost to goal: every source cell is lethal (goal %s)",
                goal_cell >= 0 ? "cell" : "side of the map edge");
  }
  int settled = 0;
  while (heap_size_ > 0) {
    const int c = heap_pop();
    done_[c] = 1;
    const float kc = key_[c];
    out->cost_m[c] = kc;
    ++settled;
    const float fc = f_[c];
    const float enter_c = entry_m(out->map_cost[c]);  // the robot goes from o into c
    const bool fav_c = favoured_[c] != 0;
    const int32_t* nb = nbr_ + static_cast<size_t>(c) * kCellNeighbours;
    const float* nd = nbr_d_ + static_cast<size_t>(c) * kCellNeighbours;
    for (int j = 0; j < kCellNeighbours; ++j) {
      const int o = nb[j];
      if (o < 0 || done_[o]) continue;
      const float fo = f_[o];
      if (fo <= 0) continue;
      const float along = fav_c && favoured_[o] ? 1.0f - p_.route_discount : 1.0f;
      heap_push_or_decrease(o, kc + nd[j] * 0.5f * (fc + fo) * along + enter_c);
    }
  }
  forget_favour();
  out->settled = settled;
  return Status::kOk;
}

void CostToGoal::forget_favour() {
  if (!any_favoured_) return;
  std::memset(favoured_, 0, static_cast<size_t>(cell_count()));
  any_favoured_ = false;
}

int CostToGoal::walk_route(const CostToGoalResult& r, double x_m, double y_m, double step_m, RoutePoint* out,
                           int max_points, bool* stuck) const {
  constexpr int kDirections = 32;
  if (stuck != nullptr) *stuck = false;
  float here = cost_at(r, x_m, y_m);
  if (here >= kUnreachable || !(step_m > 0)) return 0;
  int n = 0;
  while (n < max_points) {
    double bx = x_m, by = y_m;
    float best = here;
    for (int a = 0; a < kDirections; ++a) {
      const double th = a * 2 * M_PI / kDirections;
      const double nx = x_m + step_m * std::cos(th), ny = y_m + step_m * std::sin(th);
      const float c = cost_at(r, nx, ny);
      if (c < best) best = c, bx = nx, by = ny;
    }
    if (best >= here) {
      if (stuck != nullptr) *stuck = std::hypot(r.goal_x_m - x_m, r.goal_y_m - y_m) > step_m;
      break;
    }
    x_m = bx, y_m = by, here = best;
    out[n++] = {static_cast<float>(x_m), static_cast<float>(y_m), here};
  }
  return n;
}

void CostToGoal::favour(double centre_x_m, double centre_y_m, const RoutePoint* points, int n) {
  if (favoured_ == nullptr || p_.route_discount <= 0) return;
  for (int i = 0; i < n; ++i) {
    const int c = map::cell_of_offset(tables_, static_cast<float>(points[i].x_m - centre_x_m),
                                      static_cast<float>(points[i].y_m - centre_y_m));
    if (c < 0) continue;
    favoured_[c] = 1;
    const int32_t* nb = neighbours(c);
    for (int j = 0; j < kCellNeighbours; ++j)
      if (nb[j] >= 0) favoured_[nb[j]] = 1;
    any_favoured_ = true;
  }
}

float CostToGoal::cost_at(const CostToGoalResult& r, double x_m, double y_m) const {
  if (r.cost_m == nullptr || !std::isfinite(x_m) || !std::isfinite(y_m)) return kUnreachable;
  const int c = cell_of_point(r, x_m, y_m);
  if (c < 0) {
    if (r.goal_on_map) return kUnreachable;
    return hypotf2(r.goal_x_m - x_m, r.goal_y_m - y_m) * p_.outside_factor;
  }
  const float f = factor_in(r, c);
  if (f <= 0) return kUnreachable;
  const double px = x_m - r.centre_x_m, py = y_m - r.centre_y_m;
  float best = kUnreachable;
  auto consider = [&](int k) {
    if (k < 0 || r.cost_m[k] >= kUnreachable) return;
    const float v = r.cost_m[k] + hypotf2(px - cx_[k], py - cy_[k]) * f + (k == c ? 0.0f : entry_m(r.map_cost[k]));
    if (v < best) best = v;
  };
  consider(c);
  const int32_t* nb = neighbours(c);
  for (int j = 0; j < kCellNeighbours; ++j) consider(nb[j]);
  // The goal itself may lie in this cell: then the straight distance to it is a bound too.
  if (r.goal_on_map && cell_of_point(r, r.goal_x_m, r.goal_y_m) == c) {
    const float d = hypotf2(r.goal_x_m - x_m, r.goal_y_m - y_m) * f;
    if (d < best) best = d;
  }
  return best;
}

}  // namespace lagr::plan
