// A diagnostic far field for simulated runs (`lagr run --far-field truth | truth-dense`): it
// separates what the far field sees from what the map and the planners make of it.
//
// The long-range vision runs as ever (it trains, classifies and is scored), but the map points
// it hands the loop carry the simulated world's truth instead of the classifier's verdict:
// super-obstacle on scrub or within kSolidClearanceM of a trunk, rock, barrel or fence, and
// super-ground elsewhere (tall grass too: the robot drives through it).
//   truth        the same points the classifier gave, one per window: perfect verdicts at the
//                far field's own resolution.
//   truth-dense  points every metre of range (2 m past 20 m) and every metre across, from 4 m
//                to 80 m, over the bearings the classifier's points span: perfect, dense
//                perception, seen through walls (no occlusion).
// Neither is the robot's: it never runs on the robot (the world's truth is the simulator's).
// The points are in the vehicle frame of the frame's pose, placed in the world by the robot's
// true pose at process() (lockstep: the pose the frame was rendered at). No heap.
#pragma once

#include "control/far_field.h"
#include "platform/sim/vehicle.h"
#include "platform/sim/world.h"

namespace lagr::app {

enum class TruthFarFieldMode { kAtClassifierPoints, kDense };

class TruthFarField : public control::FarFieldClassifier {
 public:
  static constexpr float kSolidClearanceM = 0.3f;
  static constexpr float kDenseNearM = 4.0f, kDenseFarM = 80.0f;

  // inner: the far field whose frames this rewrites (it must outlive this); truth: the robot's
  // true state, read at every process().
  void init(control::FarFieldClassifier* inner, const sim::SimWorld* world, const sim::VehicleState* truth,
            TruthFarFieldMode mode);
  const char* name() const override { return mode_ == TruthFarFieldMode::kDense ? "truth-dense" : "truth"; }
  Status process(int head, ConstImageU8 left_rgb, const stereo::StereoSupervisor& supervisor, uint64_t now_us,
                 map::EnergyPoint* out, int cap, int* count, control::FarFieldStats* stats, Error* err) override;

  // The world's class at a world point: msg::kSuperObstacle or msg::kSuperGround.
  static uint8_t truth_class(const sim::SimWorld& world, float x_m, float y_m);

 private:
  control::FarFieldClassifier* inner_ = nullptr;
  const sim::SimWorld* world_ = nullptr;
  const sim::VehicleState* truth_ = nullptr;
  TruthFarFieldMode mode_ = TruthFarFieldMode::kAtClassifierPoints;
};

}  // namespace lagr::app
