#include "app/truth_far_field.h"

#include <cmath>

namespace lagr::app {

void TruthFarField::init(control::FarFieldClassifier* inner, const sim::SimWorld* world, const sim::VehicleState* truth,
                         TruthFarFieldMode mode) {
  inner_ = inner;
  world_ = world;
  truth_ = truth;
  mode_ = mode;
}

uint8_t TruthFarField::truth_class(const sim::SimWorld& world, float x_m, float y_m) {
  const bool blocked = world.terrain().surface_at(x_m, y_m) == sim::Surface::kScrub ||
                       world.obstacle_clearance_m(x_m, y_m, 1.0f) < kSolidClearanceM;
  return blocked ? msg::kSuperObstacle : msg::kSuperGround;
}

Status TruthFarField::process(int head, ConstImageU8 left_rgb, const stereo::StereoSupervisor& supervisor,
                              uint64_t now_us, map::EnergyPoint* out, int cap, int* count,
                              control::FarFieldStats* stats, Error* err) {
  const Status s = inner_->process(head, left_rgb, supervisor, now_us, out, cap, count, stats, err);
  if (s != Status::kOk) return s;
  int n = *count;
  if (mode_ == TruthFarFieldMode::kDense && n > 0) {
    float lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; ++i) {
      const float b = std::atan2(out[i].y_m, out[i].x_m);
      lo = std::fmin(lo, b);
      hi = std::fmax(hi, b);
    }
    n = 0;
    for (float r = kDenseNearM; r <= kDenseFarM && n < cap; r += r < 20.0f ? 1.0f : 2.0f) {
      for (float b = lo; b <= hi && n < cap; b += 1.0f / r) {
        out[n].x_m = r * std::cos(b);
        out[n].y_m = r * std::sin(b);
        ++n;
      }
    }
  }
  const double c = std::cos(truth_->yaw_rad), sn = std::sin(truth_->yaw_rad);
  for (int i = 0; i < n; ++i) {
    const float wx = static_cast<float>(truth_->x_m + c * out[i].x_m - sn * out[i].y_m);
    const float wy = static_cast<float>(truth_->y_m + sn * out[i].x_m + c * out[i].y_m);
    for (float& q : out[i].q) q = 0;
    out[i].q[truth_class(*world_, wx, wy)] = 1;
  }
  *count = n;
  if (stats != nullptr) stats->points = n;
  return Status::kOk;
}

}  // namespace lagr::app
