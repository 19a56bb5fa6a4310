#include "app/run_pictures.h"

#include <cmath>
#include <cstdio>

#include "io/image_file.h"
#include "map/map_image.h"
#include "stereo/label_picture.h"

namespace lagr::app {
namespace {

constexpr float kCourseMetresPerPixel = 0.25f;

void put(ImageU8 img, int x, int y, uint8_t r, uint8_t g, uint8_t b) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  uint8_t* p = &img.at(x, y);
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

void disc(ImageU8 img, int cx, int cy, int radius, uint8_t r, uint8_t g, uint8_t b) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (dx * dx + dy * dy <= radius * radius) put(img, cx + dx, cy + dy, r, g, b);
}

void line(ImageU8 img, float x0, float y0, float x1, float y1, uint8_t r, uint8_t g, uint8_t b) {
  const int n = static_cast<int>(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))) + 1;
  for (int k = 0; k <= n; ++k) {
    const float t = static_cast<float>(k) / n;
    put(img, static_cast<int>(std::lround(x0 + t * (x1 - x0))), static_cast<int>(std::lround(y0 + t * (y1 - y0))), r, g,
        b);
  }
}

// Copies src into dst at (x, y), clipped.
void blit(ConstImageU8 src, ImageU8 dst, int x0, int y0) {
  for (int y = 0; y < src.height && y0 + y < dst.height; ++y) {
    const uint8_t* s = src.row(y);
    uint8_t* d = dst.row(y0 + y) + static_cast<ptrdiff_t>(x0) * 3;
    for (int x = 0; x < src.width && x0 + x < dst.width; ++x) {
      for (int c = 0; c < 3; ++c) d[x * 3 + c] = s[x * src.channels + (src.channels >= 3 ? c : 0)];
    }
  }
}

}  // namespace

Status RunPictures::init(const sim::SimWorld& world, const char* out_dir, Error* err) {
  world_ = &world;
  out_dir_ = out_dir;
  view_ = sim::course_map_view(world.course(), kCourseMetresPerPixel);
  return alloc_pictures(view_.width, view_.height, err);
}

Status RunPictures::init_without_course(const char* out_dir, Error* err) {
  out_dir_ = out_dir;
  return alloc_pictures(1, 1, err);
}

Status RunPictures::alloc_pictures(int course_width, int course_height, Error* err) {
  const int panel_w = 512 * 2, panel_h = 384 + kMapPx;
  const size_t course_bytes = image_footprint_bytes(course_width, course_height, 3, 1);
  const size_t panel_bytes = image_footprint_bytes(panel_w, panel_h, 3, 1);
  const size_t bytes = (course_bytes > panel_bytes ? course_bytes : panel_bytes) +
                       image_footprint_bytes(kMapPx, kMapPx, 3, 1) + image_footprint_bytes(512, 384, 3, 1);
  Status s = pool_.init(bytes, err);
  // The course picture and the panel share their bytes (the smaller carved first, then released):
  // each write redraws every pixel of its own picture, so neither reads what the other left.
  const size_t shared = pool_.mark();
  const bool course_first = course_bytes <= panel_bytes;
  if (s == Status::kOk) s = course_first ? pool_.alloc(course_width, course_height, 3, &course_, err)
                                         : pool_.alloc(panel_w, panel_h, 3, &panel_, err);
  if (s == Status::kOk) pool_.release_to(shared);
  if (s == Status::kOk) s = course_first ? pool_.alloc(panel_w, panel_h, 3, &panel_, err)
                                         : pool_.alloc(course_width, course_height, 3, &course_, err);
  if (s == Status::kOk) s = pool_.alloc(kMapPx, kMapPx, 3, &map_, err);
  if (s == Status::kOk) s = pool_.alloc(512, 384, 3, &scratch_, err);
  return s;
}

void RunPictures::note_cycle(const control::CycleReport&) {}

Status RunPictures::write_trajectory(const sim::SimRobot& robot, Error* err) {
  return write_trajectory(robot.trajectory(), robot.trajectory_count(), robot.stats(), err);
}

Status RunPictures::write_trajectory(const sim::TrajectoryPoint* points, int count, const sim::RunStats& stats,
                                     Error* err) {
  if (world_ == nullptr) return fail(err, Status::kInvalidArgument, "run pictures: no course to draw the trajectory on");
  Status s = sim::draw_course_map(*world_, view_, course_, err);
  if (s != Status::kOk) return s;
  const uint8_t yellow[3] = {255, 220, 0};
  sim::draw_trajectory(view_, points, count, stats, yellow, course_);
  char path[1200];
  snprintf(path, sizeof path, "%s/trajectory.png", out_dir_);
  return io::write_png(path, course_, err);
}

void RunPictures::draw_map(const control::DrivingLoop& loop, const control::CycleReport& r, ImageU8 out) {
  const map::PolarMap& m = loop.long_range().map();
  const double mpp = kMapSpanM / out.width;
  Error err;
  map::render_cartesian(m, r.t_us, mpp, out, &err);
  // Cost-to-goal contours every 5 m, over the cells.
  const plan::CostToGoalResult* f = loop.goal_field();
  const double cx = m.centre_x_m(), cy = m.centre_y_m();
  auto to_px = [&](double x, double y, float* u, float* v) {
    *u = static_cast<float>((x - cx) / mpp + out.width / 2.0);
    *v = static_cast<float>(out.height / 2.0 - (y - cy) / mpp);
  };
  if (f != nullptr) {
    const plan::CostToGoal& ctg = loop.long_range().cost_to_goal();
    for (int y = 0; y < out.height; y += 1) {
      for (int x = 0; x < out.width; x += 1) {
        const double wx = cx + (x - out.width / 2.0) * mpp, wy = cy + (out.height / 2.0 - y) * mpp;
        const float c = ctg.cost_at(*f, wx, wy);
        if (c >= plan::kUnreachable) continue;
        const float cr = ctg.cost_at(*f, wx + mpp, wy), cd = ctg.cost_at(*f, wx, wy - mpp);
        const int band = static_cast<int>(c / 5.0f);
        if ((cr < plan::kUnreachable && static_cast<int>(cr / 5.0f) != band) ||
            (cd < plan::kUnreachable && static_cast<int>(cd / 5.0f) != band)) {
          put(out, x, y, 80, 160, 255);
        }
      }
    }
  }
  float u, v;
  to_px(r.goal_x_m, r.goal_y_m, &u, &v);
  disc(out, static_cast<int>(u), static_cast<int>(v), 4, 0, 120, 255);
  to_px(r.pose_local.x_m, r.pose_local.y_m, &u, &v);
  disc(out, static_cast<int>(u), static_cast<int>(v), 3, 255, 255, 255);
  line(out, u, v, u + 12 * static_cast<float>(std::cos(r.pose_local.yaw_rad)),
       v - 12 * static_cast<float>(std::sin(r.pose_local.yaw_rad)), 255, 255, 255);
}

Status RunPictures::write_map_snapshot(const control::DrivingLoop& loop, const control::CycleReport& r, int index,
                                       Error* err) {
  if (!loop.params().long_range) return Status::kOk;
  draw_map(loop, r, map_);
  char path[1200];
  snprintf(path, sizeof path, "%s/map_%04d.png", out_dir_, index);
  return io::write_png(path, map_, err);
}

void RunPictures::draw_grid(const control::DrivingLoop& loop, const control::CycleReport& r, ImageU8 out) {
  const plan::ObstacleGrid& g = loop.grid();
  const double mpp = 8.0 / out.width;  // 8 m square about the robot
  const double cx = r.pose_local.x_m, cy = r.pose_local.y_m;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const double wx = cx + (x - out.width / 2.0) * mpp, wy = cy + (out.height / 2.0 - y) * mpp;
      const float h = g.height_m(wx, wy, r.t_us);
      uint8_t c[3] = {60, 60, 60};
      if (h >= 0) {
        const float t = std::min(1.0f, h / loop.params().planner.lethal_height_m);
        c[0] = static_cast<uint8_t>(40 + 215 * t);
        c[1] = static_cast<uint8_t>(170 * (1 - t));
        c[2] = static_cast<uint8_t>(40 * (1 - t));
      }
      put(out, x, y, c[0], c[1], c[2]);
    }
  }
  const plan::TrajectorySet& ts = loop.trajectories();
  const double cs = std::cos(r.pose_local.yaw_rad), sn = std::sin(r.pose_local.yaw_rad);
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < ts.count(); ++i) {
      const bool chosen = i == r.plan.index;
      if ((pass == 1) != chosen) continue;
      const plan::Trajectory& t = ts.trajectory(i);
      const plan::TrajectoryPose* ps = ts.poses(t);
      for (int k = 0; k + 1 < t.pose_count; ++k) {
        const double ax = cx + cs * ps[k].x_m - sn * ps[k].y_m, ay = cy + sn * ps[k].x_m + cs * ps[k].y_m;
        const double bx = cx + cs * ps[k + 1].x_m - sn * ps[k + 1].y_m, by = cy + sn * ps[k + 1].x_m + cs * ps[k + 1].y_m;
        const float u0 = static_cast<float>((ax - cx) / mpp + out.width / 2.0), v0 = static_cast<float>(out.height / 2.0 - (ay - cy) / mpp);
        const float u1 = static_cast<float>((bx - cx) / mpp + out.width / 2.0), v1 = static_cast<float>(out.height / 2.0 - (by - cy) / mpp);
        if (chosen) line(out, u0, v0, u1, v1, 255, 255, 255);
        else line(out, u0, v0, u1, v1, 90, 140, 200);
      }
    }
  }
  disc(out, out.width / 2, out.height / 2, 3, 255, 255, 0);
}

Status RunPictures::write_panel(const control::DrivingLoop& loop, const control::CycleReport& r,
                                const sim::SimStereoCamera&, int index, Error* err) {
  return write_panel(loop, r, index, err);
}

Status RunPictures::write_panel(const control::DrivingLoop& loop, const control::CycleReport& r, int index,
                                Error* err) {
  const platform::StereoFrame& f = loop.last_frame();
  for (int y = 0; y < panel_.height; ++y)
    for (size_t x = 0; x < panel_.row_samples(); ++x) panel_.row(y)[x] = 20;
  if (!f.left.empty()) {
    blit(f.left, panel_, 0, 0);
    const control::LongRangeStage& lr = loop.long_range();
    if (stereo::draw_label_overlay(f.left, lr.windows(), lr.labels(), lr.window_count(), 1.0f, scratch_) ==
        Status::kOk)
      blit(scratch_, panel_, 512, 0);
  }
  ImageU8 grid = panel_.crop(0, 384 + (kMapPx - kGridPx) / 2, kGridPx, kGridPx);
  draw_grid(loop, r, grid);
  draw_map(loop, r, map_);
  blit(map_, panel_, 512, 384);
  char path[1200];
  snprintf(path, sizeof path, "%s/panel_%04d.png", out_dir_, index);
  return io::write_png(path, panel_, err);
}

}  // namespace lagr::app
