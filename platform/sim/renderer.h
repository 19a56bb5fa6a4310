// Renders what one stereo head sees: both colour images, and for the left camera the ground-truth
// depth and class of every pixel.
//
// Method (all on one core, every buffer allocated by init()):
//  1. Geometry into a per-camera G-buffer (1/z and a triangle id per pixel) with the z-buffer
//     rasteriser of raster.h: a terrain mesh in polar rings around the head (rings grow
//     geometrically with range, so triangles stay a pixel or two wide from 0.4 m to 400 m: a
//     distance LOD without cracks), the objects' static meshes (culled to the view, far level of
//     detail past kLodSwitchM), and tall grass stems generated around the head each frame
//     (thinned and widened with range so each stays about a pixel wide).
//  2. Deferred shading per pixel at its world point: procedural world-space textures filtered by
//     the pixel's footprint (noise.h), the sun with hard shadows (sun_shadow.h) and sky light, sky
//     with clouds and the sun's disc, haze with range.
//  3. The camera: a 3-tap lens blur, veiling glare around the sun, a soft-shoulder tone curve and
//     gamma, 1.5 DN of sensor noise; the right camera has 1.5% more gain than the left.
// The left and right images are rendered from the same world, so a stereo matcher finds every
// textured point at the disparity of its true depth.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/status.h"
#include "platform/sim/init_array.h"
#include "platform/sim/raster.h"
#include "platform/sim/eye_worker.h"
#include "platform/sim/world.h"

namespace lagr::sim {

struct RenderedPair {
  ImageU8 left;       // RGB
  ImageU8 right;      // RGB
  ImageF32 depth_m;   // left camera: depth along the optical axis (m), 0 = sky
  ImageU8 classes;    // left camera: SimClass per pixel
};

struct RenderStats {
  uint32_t terrain_triangles = 0;
  uint32_t object_triangles = 0;
  uint32_t grass_blades = 0;
  uint32_t objects_drawn = 0;
};

// A grass stem generated around the head for one frame.
struct GrassBlade {
  float base[3];
  float height_m;
  float wx, wy;    // half width vector at the base (horizontal)
  float lean[2];   // tip offset
  float nx, ny;    // horizontal normal of the blade's plane
  float shade;     // colour variation in [0, 1]
};

// What one render() call fills and uses up before it returns: both cameras' G-buffers (1/z and
// ids), a radiance row and the lens blur's ring of rows, the frame's terrain mesh and grass stems
// (6.8 MB at 512x384; whole-image radiance and blur planes were 9.4 MB more). Renderers that
// render one at a time on one thread, as the simulated robot's two heads do, can share one: each
// keeps only its own output images.
class RenderScratch {
 public:
  // @retval kOk, kInvalidArgument (size), kOutOfMemory
  Status init(int width_px, int height_px, Error* err);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  friend class StereoRenderer;
  int width_ = 0, height_ = 0;
  ImagePool pool_;
  ImageF32 depth_[2];
  ImageF32 id_[2];  // u32 ids in f32-sized planes
  ImageF32 radiance_[2];  // one row: shaded, then blurred across into blur_
  ImageF32 blur_[2];      // kBlurRingRows rows, row r in r % kBlurRingRows
  InitArray<float> mesh_world_;
  InitArray<float> mesh_camera_[2];  // per eye, so the two eyes can render at once
  InitArray<uint8_t> mesh_outside_[2];
  InitArray<GrassBlade> blades_;
};

class StereoRenderer {
 public:
  static constexpr float kGrassRangeM = 12.0f;   // stems are geometry out to here, a raised layer beyond
  static constexpr int kMaxBlades = 60000;
  static constexpr int kRings = 160;             // terrain mesh: rings from kMinRangeM to kMaxRangeM
  static constexpr int kSpokes = 200;            // and spokes across the head's field of view
  static constexpr float kMinRangeM = 0.4f;
  static constexpr float kMaxRangeM = 400.0f;
  static constexpr int kBlurRingRows = 3;        // the lens blur's vertical taps
  // Scrub: upright stems kStemSpacingM apart, each a third of that thick (solid where
  // cos(2 pi lateral / spacing) >= kStemKeepCos); the gaps between them are holes (what lies
  // behind shows through) while they span kGapOpenPx or more, and close one by one (by a hash of
  // the gap) down to kGapClosedPx, so no open gap is ever thinner than that.
  static constexpr float kStemSpacingM = 0.12f;
  static constexpr float kStemKeepCos = 0.5f;
  static constexpr float kStemGapM = kStemSpacingM * 2.0f / 3.0f;  // acos(0.5) = pi / 3 each side
  static constexpr float kGapOpenPx = 2.5f, kGapClosedPx = 2.0f;
  // The share of a bush's stem gaps that are open seen from dist_m (1 within 12.5 m at 390 px,
  // 0 past 15.6 m).
  static float stem_gaps_open(float dist_m, float fx_px) {
    const float t = (kStemGapM * fx_px / dist_m - kGapClosedPx) / (kGapOpenPx - kGapClosedPx);
    return t <= 0 ? 0.0f : (t < 1 ? t : 1.0f);
  }

  // `world` must outlive the renderer; calib gives the image size and intrinsics (the pose comes
  // with each render call). `shared`, when given, is the scratch to render in (it must outlive the
  // renderer, be of calib's size, and never be used by two renders at once); else it has its own.
  // @retval kOk, kInvalidArgument (calibration, a shared scratch of another size), kOutOfMemory
  Status init(const SimWorld* world, const StereoCalib& calib, Error* err, RenderScratch* shared = nullptr);

  // Renders the pair for a left camera at T_world_from_left (camera frame as in camera_model.h,
  // world frame x east, y north, z up). `frame` seeds the sensor noise. The images stay valid
  // until the next call. No heap allocation.
  // @retval kOk, kInvalidArgument (a non-finite pose)
  Status render(const Eigen::Isometry3d& T_world_from_left, uint32_t frame, RenderedPair* out, Error* err);

  // Renders the right eye in a thread of its own while the caller renders the left (the thread is
  // started here; the frames are byte-identical either way). Off by default.
  // @retval kOk, kIoError (no thread)
  Status set_parallel_eyes(bool on, Error* err);
  bool parallel_eyes() const { return parallel_; }

  // Seeds the sensor noise with the run's seed as well as the frame number (default 1).
  void set_noise_seed(uint32_t seed) { noise_seed_ = seed; }
  const RenderStats& stats() const { return stats_; }
  const StereoCalib& calib() const { return calib_; }

 private:
  struct CameraView {
    Eigen::Matrix3f R_cam_from_world;
    Eigen::Vector3f origin_world;
    Eigen::Vector3f ray0, ray_du, ray_dv;  // world direction of pixel (u, v) = ray0 + u du + v dv (z_cam = 1)
    float planes[4][3];                    // side planes of the frustum (camera frame, unit normals)
    Perforation holes;                     // this view's porous-brush test
    DepthTarget target;
    ImageF32 radiance;  // linear RGB, the row being shaded
    ImageU8 image;
    float gain;
    // The eye's own scratch and counts (the two eyes may render at once).
    float* mesh_camera = nullptr;     // the frame's terrain mesh in this camera's frame
    uint8_t* mesh_outside = nullptr;  // per vertex: the view planes it lies beyond
    ImageF32 blur;      // the ring of rows blurred across (kBlurRingRows)
    uint32_t terrain_triangles = 0, object_triangles = 0, objects_drawn = 0;
  };
  void render_eye(int ci);
  static void eye_job(void* self, int ci) { static_cast<StereoRenderer*>(self)->render_eye(ci); }
  void setup_view(CameraView* v, const Eigen::Isometry3d& T_world_from_camera);
  void build_terrain_mesh(const Eigen::Vector3f& head_world, float axis_yaw_rad, float half_span_rad);
  void build_blades(const Eigen::Vector3f& head_world, float axis_yaw_rad, float half_span_rad);
  void draw_terrain(CameraView* v);
  void draw_objects(CameraView* v);
  void draw_blades(CameraView* v);
  // Shades rows [y_begin, y_end) into radiance rows 0.. (and the truth images when asked).
  void shade(CameraView* v, bool want_truth, int y_begin, int y_end);
  // Shades every row (through shade()) and develops it: blur, tone curve, noise into image.
  void develop(CameraView* v, bool want_truth, uint32_t frame, uint32_t camera_index);

  const SimWorld* world_ = nullptr;
  StereoCalib calib_;
  PinholeProjector projector_;
  ImagePool pool_;
  CameraView views_[2];
  ImageF32 depth_truth_;
  ImageU8 class_truth_;
  RenderScratch own_scratch_;  // unused when a shared one is given
  EyeWorker eyes_;
  bool parallel_ = false;
  uint32_t frame_ = 0;  // the frame being rendered (for the eye thread)
  Eigen::Vector3f head_world_ = Eigen::Vector3f::Zero();  // midway between the pair's eyes

  // Terrain mesh of the current frame (in the scratch).
  float* mesh_world_ = nullptr;     // (kRings + 1) * (kSpokes + 1) * 3
  GrassBlade* blades_ = nullptr;
  int blade_count_ = 0;
  uint8_t tone_lut_[4096];
  uint32_t noise_seed_ = 1;
  RenderStats stats_;
};

// Triangle ids in the G-buffer.
constexpr uint32_t kIdNone = 0;
constexpr uint32_t kIdTerrain = 0xF0000000u;
constexpr uint32_t kIdBladeBase = 0xE0000000u;  // + blade index
// Static mesh triangle k has id 1 + k.

}  // namespace lagr::sim
