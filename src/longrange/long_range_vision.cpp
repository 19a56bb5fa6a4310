#include "longrange/long_range_vision.h"

#include <cmath>

namespace lagr::longrange {

Status LongRangeVision::init(const StereoCalib& calib, const LongRangeParams& params,
                             const features::DbnWeights& weights, ImagePool* pool, Error* err,
                             const LongRangeVision* scratch_from, LongRangeVision* classifier_from) {
  if (ready_) return fail(err, Status::kInvalidArgument, "long-range vision: init called twice");
  if (!(params.min_coverage >= 0 && params.min_coverage <= 1) ||
      !(params.min_label_confidence >= 0 && params.min_label_confidence <= 1)) {
    return fail(err, Status::kInvalidArgument, "long-range vision: min coverage %g, min confidence %g (0..1)",
                params.min_coverage, params.min_label_confidence);
  }
  Status s = model_.init(calib, err);
  if (s != Status::kOk) return s;
  if ((s = pyramid_.init(calib, params.pyramid, pool, err, scratch_from ? &scratch_from->pyramid_ : nullptr)) !=
      Status::kOk)
    return s;
  if ((s = features_.init(pyramid_, weights, pool, err)) != Status::kOk) return s;
  if (classifier_from != nullptr) {
    if (!classifier_from->ready_)
      return fail(err, Status::kInvalidArgument, "long-range vision: the classifier to share is not initialised");
    classifier_ = classifier_from->classifier_;
  } else if ((s = own_classifier_.init(params.classifier, err)) != Status::kOk) {
    return s;
  }
  void* mem = nullptr;
  if ((s = pool->alloc_raw(sizeof(WindowOutput) * pyramid_.window_count(), &mem, err)) != Status::kOk) return s;
  out_ = static_cast<WindowOutput*>(mem);
  for (int w = 0; w < pyramid_.window_count(); ++w) out_[w] = WindowOutput();
  params_ = params;
  ready_ = true;
  return Status::kOk;
}

Status LongRangeVision::set_ground(const Eigen::Vector3d& normal, double offset_m, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "long-range vision: not initialised");
  LevelledView view;
  Status s = view.init(model_, normal, offset_m, err);
  if (s != Status::kOk) return s;
  view_ = view;
  if ((s = pyramid_.place(view_, err)) != Status::kOk) return s;
  grounded_ = true;
  return Status::kOk;
}

Status LongRangeVision::build_pyramid(ConstImageU8 rgb, Error* err) {
  if (!ready_ || !grounded_) {
    return fail(err, Status::kInvalidArgument, "long-range vision: %s", ready_ ? "no ground set" : "not initialised");
  }
  return pyramid_.build(rgb, view_, err);
}

Status LongRangeVision::compute_features(Error* err) { return features_.run(pyramid_, err); }

void LongRangeVision::learn(const WindowLabel* labels, uint64_t now_us, LongRangeFrame* frame) {
  const int n = pyramid_.window_count();
  for (int w = 0; w < n; ++w) {
    out_[w].label = labels ? labels[w].label : msg::kUnlabelled;
    out_[w].trained = false;
    // Every window the frame classifies feeds the input statistics, labelled or not.
    if (pyramid_.window(w).coverage >= params_.min_coverage) classifier_->observe(features_.features(w));
  }
  if (labels) {
    for (int w = 0; w < n; ++w) {
      const WindowLabel& l = labels[w];
      if (l.label >= msg::kTerrainClassCount) continue;
      ++frame->labelled;
      if (pyramid_.window(w).coverage < params_.min_coverage || l.confidence < params_.min_label_confidence) continue;
      out_[w].trained = classifier_->add_sample(features_.features(w), l.label, now_us);
      frame->trained += out_[w].trained ? 1 : 0;
    }
  }
  frame->train_kl = classifier_->train();
}

void LongRangeVision::classify(LongRangeFrame* frame) {
  const int n = pyramid_.window_count();
  for (int w = 0; w < n; ++w) {
    WindowOutput& o = out_[w];
    const PyramidWindow& win = pyramid_.window(w);
    classifier_->predict(features_.features(w), o.q, o.energy);
    o.classified = win.on_ground && win.coverage >= params_.min_coverage;
    int best = 0;
    for (int c = 1; c < msg::kTerrainClassCount; ++c) best = o.q[c] > o.q[best] ? c : best;
    o.predicted = o.classified ? static_cast<uint8_t>(best) : msg::kUnlabelled;
    frame->classified += o.classified ? 1 : 0;
  }
}

Status LongRangeVision::process(ConstImageU8 rgb, const WindowLabel* labels, uint64_t now_us, LongRangeFrame* frame,
                                Error* err) {
  *frame = LongRangeFrame();
  Status s = build_pyramid(rgb, err);
  if (s != Status::kOk) return s;
  if ((s = compute_features(err)) != Status::kOk) return s;
  frame->t_us = now_us;
  frame->windows = pyramid_.window_count();
  learn(labels, now_us, frame);
  classify(frame);
  frame->out = out_;
  return Status::kOk;
}

int to_energy_points(const LongRangeFrame& frame, const PyramidWindow* windows, map::EnergyPoint* out, int cap) {
  int n = 0;
  for (int w = 0; w < frame.windows && n < cap; ++w) {
    const WindowOutput& o = frame.out[w];
    if (!o.classified) continue;
    map::EnergyPoint& p = out[n++];
    p.x_m = windows[w].x_m;
    p.y_m = windows[w].y_m;
    for (int c = 0; c < msg::kTerrainClassCount; ++c) p.q[c] = o.q[c];
  }
  return n;
}

}  // namespace lagr::longrange
