#include "app/run_far_field_score.h"

#include "app/near_far_sim.h"

namespace lagr::app {

Status RunFarFieldScore::init(const control::LongRangeVisionClassifier& vision, int heads, const StereoCalib* calibs,
                              Error* err) {
  if (heads < 1 || heads > control::kMaxLongRangeHeads)
    return fail(err, Status::kInvalidArgument, "far-field score: %d heads", heads);
  // The evaluators' tables and the self-scorer's cells: measured 5.1 MB for two heads.
  Status s = pool_.init(8u << 20, err);
  if (s != Status::kOk) return s;
  const longrange::LongRangeVision* visions[control::kMaxLongRangeHeads] = {};
  for (int h = 0; h < heads; ++h) {
    visions[h] = &vision.vision(h);
    checks_[h] = stereo::tile_windows(calibs[h].width_px, calibs[h].height_px, kCheckWinW, kCheckWinH, rects_[h],
                                      kMaxChecks);
    if (checks_[h] <= 0)
      return fail(err, Status::kInvalidArgument, "far-field score: head %d (%dx%d px) gives no check windows", h,
                  calibs[h].width_px, calibs[h].height_px);
  }
  sim_truth_of_class(truth_of_class_);
  scored_frames_ = vision.frames();
  return score_.init(visions, heads, longrange::FarFieldScoreParams(), &pool_, err);
}

Status RunFarFieldScore::add(const control::DrivingLoop& loop, const control::LongRangeVisionClassifier& vision,
                             const msg::Pose2D& pose, ConstImageU8 classes, Error* err) {
  if (vision.frames() == scored_frames_) return Status::kOk;
  scored_frames_ = vision.frames();
  const int head = vision.last_head();
  // The loop's supervisor still holds the frame the vision just learnt from (the same head).
  const stereo::StereoSupervisor& sup = loop.long_range().supervisor();
  if (loop.long_range().supervisor_head() != head) return Status::kOk;
  Status s = sup.label_windows(rects_[head], checks_[head], 1.0f, labels_, err);
  if (s != Status::kOk) return s;
  return score_.add_frame(head, pose, vision.vision(head), vision.last_frame(), labels_, checks_[head], classes,
                          classes.data ? truth_of_class_ : nullptr, err);
}

}  // namespace lagr::app
