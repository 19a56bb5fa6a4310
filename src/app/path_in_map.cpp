#include "app/path_in_map.h"

#include <algorithm>
#include <cmath>

namespace lagr::app {

const double kPathBandEdgesM[kPathBands + 1] = {0, 12, 20, 40, 80};
const char* const kPathBandNames[kPathBands] = {"to_12", "12_20", "20_40", "40_80"};

void PathInMap::init(const sim::Point2f* points, int point_count, const PathInMapParams& p) {
  pts_ = points;
  n_ = point_count;
  p_ = p;
  length_m_ = 0;
  for (int i = 1; i < n_; ++i)
    length_m_ += std::hypot(pts_[i].x_m - pts_[i - 1].x_m, pts_[i].y_m - pts_[i - 1].y_m);
  for (PathBandStats& b : bands_) b = PathBandStats();
  frames_ = 0;
}

double PathInMap::nearest_along(double x, double y) const {
  double best_d2 = 1e300, best_along = 0, along = 0;
  for (int i = 1; i < n_; ++i) {
    const double ax = pts_[i - 1].x_m, ay = pts_[i - 1].y_m;
    const double ex = pts_[i].x_m - ax, ey = pts_[i].y_m - ay;
    const double len2 = ex * ex + ey * ey, len = std::sqrt(len2);
    const double t = len2 > 0 ? std::clamp(((x - ax) * ex + (y - ay) * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = ax + t * ex - x, dy = ay + t * ey - y;
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      best_along = along + t * len;
    }
    along += len;
  }
  return best_along;
}

void PathInMap::point_at(double along_m, double* x, double* y) const {
  for (int i = 1; i < n_; ++i) {
    const double ex = pts_[i].x_m - pts_[i - 1].x_m, ey = pts_[i].y_m - pts_[i - 1].y_m;
    const double len = std::hypot(ex, ey);
    if (along_m <= len || i == n_ - 1) {
      const double t = len > 0 ? std::min(along_m / len, 1.0) : 0.0;
      *x = pts_[i - 1].x_m + t * ex;
      *y = pts_[i - 1].y_m + t * ey;
      return;
    }
    along_m -= len;
  }
  *x = n_ ? pts_[0].x_m : 0;
  *y = n_ ? pts_[0].y_m : 0;
}

void PathInMap::add_frame(double robot_x_m, double robot_y_m, double shift_x_m, double shift_y_m, PathCellFn cell,
                          const void* ctx) {
  if (n_ < 2 || frames_ >= kMaxFrames) return;
  const double from = nearest_along(robot_x_m, robot_y_m);
  double open = p_.ahead_m;
  bool broken = false;
  for (double a = p_.sample_m; a <= p_.ahead_m + 1e-9 && from + a <= length_m_; a += p_.sample_m) {
    double wx, wy;
    point_at(from + a, &wx, &wy);
    const double r = std::hypot(wx - robot_x_m, wy - robot_y_m);
    int b = 0;
    while (b < kPathBands && r >= kPathBandEdgesM[b + 1]) ++b;
    if (b == kPathBands) continue;  // the path swings out beyond the last band
    const PathSampleView v = cell(ctx, wx - shift_x_m, wy - shift_y_m);
    if (!v.on_map) continue;
    PathBandStats& s = bands_[b];
    ++s.samples;
    if (v.lethal) {
      ++s.lethal;
      if (!broken) open = a;
      broken = true;
    } else {
      s.unknown += v.unknown;
      s.factor_sum += v.factor;
    }
  }
  open_[frames_++] = static_cast<float>(open);
}

double PathInMap::median_open_along_m() {
  if (frames_ == 0) return 0;
  std::copy(open_, open_ + frames_, sorted_);
  std::nth_element(sorted_, sorted_ + frames_ / 2, sorted_ + frames_);
  return sorted_[frames_ / 2];
}

namespace {

// A band's shares of lethal and unknown samples, and the mean factor of the rest.
struct BandShares {
  double lethal = 0, unknown = 0, factor = 0;
};

BandShares shares(const PathBandStats& s) {
  BandShares out;
  if (s.samples == 0) return out;
  out.lethal = static_cast<double>(s.lethal) / s.samples;
  out.unknown = static_cast<double>(s.unknown) / s.samples;
  const long open = s.samples - s.lethal;
  out.factor = open > 0 ? s.factor_sum / open : 0.0;
  return out;
}

}  // namespace

void PathInMap::write_json(FILE* f) {
  fprintf(f, "{\"frames\": %d, \"open_along_m_median\": %.1f, \"bands\": {", frames_, median_open_along_m());
  for (int b = 0; b < kPathBands; ++b) {
    const BandShares s = shares(bands_[b]);
    fprintf(f, "%s\"%s\": {\"samples\": %ld, \"lethal\": %.4f, \"unknown\": %.4f, \"mean_factor\": %.3f}",
            b ? ", " : "", kPathBandNames[b], bands_[b].samples, s.lethal, s.unknown, s.factor);
  }
  fputs("}}", f);
}

void PathInMap::print_line(FILE* f) {
  fprintf(f, "path_in_map: frames=%d open_along_m_median=%.1f", frames_, median_open_along_m());
  for (int b = 0; b < kPathBands; ++b) {
    const BandShares s = shares(bands_[b]);
    fprintf(f, "  %s: lethal=%.0f%% unknown=%.0f%% factor=%.2f", kPathBandNames[b], 100 * s.lethal, 100 * s.unknown,
            s.factor);
  }
  fputc('\n', f);
}

}  // namespace lagr::app
