#include "control/far_field_vision.h"

#include "longrange/supervisor_labels.h"

namespace lagr::control {

Status LongRangeVisionClassifier::init(const StereoCalib* calibs, int heads, const longrange::LongRangeParams& params,
                                       const features::DbnWeights& weights, Error* err) {
  if (heads < 1 || heads > kMaxHeads)
    return fail(err, Status::kInvalidArgument, "long-range vision: %d heads (1..%d)", heads, kMaxHeads);
  heads_ = heads;
  Status s = pool_.init(kPoolBytes, err);
  if (s != Status::kOk) return s;
  for (int i = 0; i < heads; ++i) {
    // One head at a time (process()), so heads of one image size share the per-frame scratch.
    const bool same_size = i > 0 && calibs[i].width_px == calibs[0].width_px && calibs[i].height_px == calibs[0].height_px;
    // ...and one online classifier: every head's labels teach it, every head's windows use it.
    if ((s = vision_[i].init(calibs[i], params, weights, &pool_, err, same_size ? &vision_[0] : nullptr,
                             i > 0 ? &vision_[0] : nullptr)) != Status::kOk)
      return s;
    // A first ground (the calibration's) so the windows exist before the first plane is fitted.
    if ((s = vision_[i].set_ground_from_calib(err)) != Status::kOk) return s;
    if (vision_[i].window_count() > max_windows_) max_windows_ = vision_[i].window_count();
  }
  void* p[3] = {};
  if ((s = pool_.alloc_raw(sizeof(stereo::WindowRect) * max_windows_, &p[0], err)) != Status::kOk) return s;
  if ((s = pool_.alloc_raw(sizeof(stereo::WindowLabel) * max_windows_, &p[1], err)) != Status::kOk) return s;
  if ((s = pool_.alloc_raw(sizeof(longrange::WindowLabel) * max_windows_, &p[2], err)) != Status::kOk) return s;
  rects_ = static_cast<stereo::WindowRect*>(p[0]);
  sup_labels_ = static_cast<stereo::WindowLabel*>(p[1]);
  labels_ = static_cast<longrange::WindowLabel*>(p[2]);
  return Status::kOk;
}

Status LongRangeVisionClassifier::process(int head, ConstImageU8 left_rgb, const stereo::StereoSupervisor& sup,
                                          uint64_t now_us, map::EnergyPoint* out, int cap, int* count,
                                          FarFieldStats* st, Error* err) {
  *count = 0;
  if (head < 0 || head >= heads_) return fail(err, Status::kInvalidArgument, "long-range vision: no head %d", head);
  longrange::LongRangeVision& v = vision_[head];
  Status s = longrange::set_ground_from_supervisor(sup, &v, err);
  if (s != Status::kOk) return s;
  const int n = v.window_count();
  if (n > max_windows_) return fail(err, Status::kTooLarge, "long-range vision: %d windows, room for %d", n, max_windows_);
  if ((s = longrange::label_from_supervisor(sup, v.windows(), n, rects_, sup_labels_, labels_, err)) != Status::kOk)
    return s;
  if ((s = v.process(left_rgb, labels_, now_us, &frame_, err)) != Status::kOk) return s;
  last_head_ = head;
  ++frames_;
  *count = longrange::to_energy_points(frame_, v.windows(), out, cap);
  if (st != nullptr) {
    st->windows = frame_.classified;
    st->trained = frame_.trained;
    st->points = *count;
    st->train_loss = frame_.train_kl;
    st->scored = st->correct = 0;
    for (int w = 0; w < frame_.windows; ++w) {
      if (labels_[w].label >= msg::kTerrainClassCount || !frame_.out[w].classified) continue;
      ++st->scored;
      if (msg::terrain_traversable(labels_[w].label) == msg::terrain_traversable(frame_.out[w].predicted)) ++st->correct;
    }
  }
  return Status::kOk;
}

}  // namespace lagr::control
