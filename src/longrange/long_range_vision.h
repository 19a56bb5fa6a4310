// The long-range vision frame (Hadsell et al., IROS 2008, Fig. 2): from one left image and the
// stereo supervisor's labels for the windows it can see, learn online and classify every window
// of the horizon-levelled pyramid out to the horizon.
//
//   vision.init(calib, params, weights, &pool, &err);        // start-up: every buffer
//   per frame:
//     vision.set_ground(normal, offset_m, &err);             // the supervisor's plane (or the
//                                                            // calibration's, set_ground_from_calib)
//     label windows vision.windows()[0 .. window_count())    // their source boxes and ground points
//     vision.process(rgb, labels, now_us, &frame, &err);     // pyramid, features, learn, classify
//
// process(): builds the pyramid on the current ground (longrange/distance_pyramid.h), runs the
// conv features for every window (longrange/window_features.h), adds each labelled window whose
// footprint lies at least min_coverage inside the image to the OnlineClassifier's class rings,
// runs one train() step, then predicts every window: q[5] and the energies w . x, with the
// window's ground point. Windows on the ground with enough coverage are `classified`: those are
// what the map takes (to_energy_points).
//
// Memory: init() allocates everything (the pool, and the classifier's rings); process() never
// touches the heap. Time is an input: now_us stamps the training samples and the outputs.
#pragma once

#include <cstdint>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/status.h"
#include "features/dbn_weights.h"
#include "longrange/distance_pyramid.h"
#include "longrange/levelled_view.h"
#include "longrange/online_classifier.h"
#include "longrange/window_features.h"
#include "map/polar_map.h"
#include "msg/terrain.h"
#include "stereo/stereo_supervisor.h"

namespace lagr::longrange {

// The frame's training labels are the stereo supervisor's own (stereo/stereo_supervisor.h): label,
// confidence and where the window lies on the ground (longrange/supervisor_labels.h fills them).
using WindowLabel = stereo::WindowLabel;

struct LongRangeParams {
  PyramidParams pyramid;
  ClassifierParams classifier;
  float min_coverage = 0.5f;          // share of a window inside the image to train on or classify it
  float min_label_confidence = 0.0f;  // labels below this are not trained on
};

struct WindowOutput {
  uint8_t label = msg::kUnlabelled;  // the supervisor's, as given
  bool trained = false;              // this frame's label went into the classifier's rings
  uint8_t predicted = msg::kUnlabelled;  // argmax q, kUnlabelled when not classified
  bool classified = false;           // on the ground and covered enough: a map point
  float q[msg::kTerrainClassCount] = {};
  float energy[msg::kTerrainClassCount] = {};
};

struct LongRangeFrame {
  uint64_t t_us = 0;
  int windows = 0;
  int labelled = 0;      // windows with a label given
  int trained = 0;       // of those, added to the rings (covered, confident, finite)
  int classified = 0;
  float train_kl = 0;    // mean KL of this frame's training step (0 with an empty ring)
  const WindowOutput* out = nullptr;  // [windows], valid until the next process()
};

class LongRangeVision {
 public:
  LongRangeVision() = default;
  LongRangeVision(const LongRangeVision&) = delete;
  LongRangeVision& operator=(const LongRangeVision&) = delete;

  // `scratch_from`, when given, is an initialised vision of the same image size whose per-frame
  // scratch (the pyramid's summed-area table) this one uses too: the two must never process() at
  // once (LongRangeVisionClassifier runs one head at a time).
  // `classifier_from`, when given, is an initialised vision whose online classifier this one learns
  // into and classifies with: the robot's heads see one terrain, and the paper has one classifier
  // (with one each, each head learnt from half the frames). Its parameters are the ones used.
  // @retval kOk, kInvalidArgument (calibration, parameters, weights, scratch_from), kOutOfMemory
  Status init(const StereoCalib& calib, const LongRangeParams& params, const features::DbnWeights& weights,
              ImagePool* pool, Error* err, const LongRangeVision* scratch_from = nullptr,
              LongRangeVision* classifier_from = nullptr);

  // The ground the pyramid is levelled on: a plane in the vehicle frame (normal up, normal . p =
  // offset_m), as the supervisor fits it. Places the windows (their boxes and ground points).
  // @retval kOk, kInvalidArgument (as LevelledView::init; the previous ground is kept)
  Status set_ground(const Eigen::Vector3d& normal, double offset_m, Error* err);
  Status set_ground_from_calib(Error* err) { return set_ground(Eigen::Vector3d::UnitZ(), 0.0, err); }

  // One frame. rgb: the calibration's size, 3 channels. labels: window_count() entries, or null
  // (no supervision this frame: classify only).
  // @retval kOk, kInvalidArgument (image, no ground set, not initialised)
  Status process(ConstImageU8 rgb, const WindowLabel* labels, uint64_t now_us, LongRangeFrame* frame, Error* err);

  int window_count() const { return pyramid_.window_count(); }
  const PyramidWindow* windows() const { return pyramid_.windows(); }
  const DistancePyramid& pyramid() const { return pyramid_; }
  const WindowFeatures& features() const { return features_; }
  const OnlineClassifier& classifier() const { return *classifier_; }
  OnlineClassifier& classifier() { return *classifier_; }
  const LevelledView& view() const { return view_; }
  const StereoCameraModel& model() const { return model_; }
  const WindowOutput* outputs() const { return out_; }
  const LongRangeParams& params() const { return params_; }

  // Stages of process(), for the benches' per-stage figures (process() calls them in this order).
  Status build_pyramid(ConstImageU8 rgb, Error* err);
  Status compute_features(Error* err);
  void learn(const WindowLabel* labels, uint64_t now_us, LongRangeFrame* frame);
  void classify(LongRangeFrame* frame);

 private:
  StereoCameraModel model_;
  LevelledView view_;
  LongRangeParams params_;
  DistancePyramid pyramid_;
  WindowFeatures features_;
  OnlineClassifier own_classifier_;
  OnlineClassifier* classifier_ = &own_classifier_;  // own_classifier_, or another head's
  WindowOutput* out_ = nullptr;
  bool ready_ = false, grounded_ = false;
};

// The classified windows as map points (vehicle frame, q as given), at most cap of them, in
// window order. Returns how many were written.
int to_energy_points(const LongRangeFrame& frame, const PyramidWindow* windows, map::EnergyPoint* out, int cap);

}  // namespace lagr::longrange
