// The horizon-levelled distance pyramid of Hadsell et al. (IROS 2008, Fig. 3): 7 bands cut from
// the levelled image (longrange/levelled_view.h) at geometrically progressing ground distances and
// subsampled by the distance, so that a thing has about the same height in pixels in every band.
//
// Band k (0 nearest .. bands-1 farthest), with t = k / (bands - 1):
//   bottom edge   the levelled row of ground distance d_k = near_m (far_m / near_m)^t
//   scale         s_k = near_scale^(1 - t) * fy / reference_focal_px   (source px per band px)
//   rows          kWindowRows band rows cover kWindowRows * s_k levelled rows above the edge
//   columns       floor(width_px / s_k) rounded down to 4 n + 5, centred on the levelled image
// plus margin_rows band rows above and below, resampled the same way, so the 16-px contrast
// normalisation sees real neighbours at the band's edges (the conv layers read only the
// kWindowRows core rows). Resampling is an area filter: each band pixel is the mean colour over
// an s_k x s_k box centred where its levelled centre falls in the source (the rows follow the
// horizon through the view's rotation), read from a summed-area table of the frame, so a band
// costs the same at any scale.
//
// Windows: 3@12x25, one row of them per band, every kWindowStride = 4 columns (conv2's grid
// after conv1's 1x4 pool): window i reads band columns [4 i, 4 i + 25), so a band of 4 n + 5
// columns has n - 4 windows. Each window knows its source-image footprint (bounding box), the
// share of it inside the image, and the ground point it stands for: where its centre column meets
// the plane at its centre row, or at the next band's edge distance d_k (far_m / near_m)^(1 /
// (bands - 1)) when the centre row sees farther than that (or lies above the horizon): a ground
// distance in [d_k, d_{k+1}] for every band.
//
// For the 512x384 LAGR head of the simulator (fy 390 px, optical centre 1.3 m up, pitched 15 deg
// down, rolled 1.5 deg), `lagr pyramid --table --calib tools/pictures/calib/lagr_sim.calib` prints:
//
//   band  near_m   far_m   scale  rows_src  width  windows  bottom_row  top_row
//      0    4.00    11.82   6.700      80.4     73       13      212.10   131.70
//      1    6.97    34.14   4.880      58.6    101       20      161.33   102.77
//      2   12.15   609.57   3.554      42.6    141       30      130.54    87.89
//      3   21.17      inf   2.588      31.1    197       44      112.29    81.23
//      4   36.88      inf   1.885      22.6    269       62      101.61    78.99
//      5   64.27      inf   1.373      16.5    369       87       95.42    78.94
//      6  112.00      inf   1.000      12.0    509      122       91.84    79.84
//
// (rows in levelled-image pixels, far_m inf: the band's top edge is above the horizon): the
// paper's reading, the first band 4 -> 11.8 m at scale 6.7, the last from 112 m past the horizon
// at scale 1. The command recomputes it for any calibration: the band's reach depends on the
// camera's height, its scale and size do not.
//
// Memory: init() sizes every band for the calibration; build() never touches the heap.
#pragma once

#include <cstdint>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/status.h"
#include "features/conv_layer.h"
#include "features/input_norm.h"
#include "longrange/levelled_view.h"

namespace lagr::longrange {

constexpr int kMaxPyramidBands = 12;
constexpr int kWindowRows = 12;
constexpr int kWindowCols = 25;
constexpr int kWindowStride = 4;
// The simulator's LAGR head (a Bumblebee with 3.8 mm lenses binned to 512x384): the focal
// length the paper's scales are quoted for.
constexpr double kLagrFocalPx = 390.0;
// 8-bit sums over this many pixels fit the 32-bit summed-area table.
constexpr double kMaxSatPixels = 16.0e6;

struct PyramidParams {
  int bands = 7;                    // 2..kMaxPyramidBands
  double near_m = 4.0;              // d_0
  double far_m = 112.0;             // d_{bands-1}
  double near_scale = 6.7;          // s_0 at reference_focal_px; the last band has scale 1 there
  double reference_focal_px = kLagrFocalPx;
  int margin_rows = 4;              // extra band rows above and below for the normalisation
  features::InputNormParams norm;
};

struct BandLayout {
  double near_m = 0;          // ground distance of the bottom edge
  double far_m = 0;           // ground distance of the top edge (+inf above the horizon)
  double scale = 1;           // source px per band px
  int width = 0;              // band columns (4 n + 5)
  int windows = 0;            // n - 4
  int first_window = 0;       // index of its first window in the pyramid's window list
  double left_col_px = 0;     // levelled column of band column 0's left edge
  double bottom_row_px = 0;   // levelled row of the bottom edge (core rows)
  double top_row_px = 0;      // levelled row of the top edge
};

struct PyramidWindow {
  uint8_t band = 0;
  uint16_t index = 0;              // within the band
  float coverage = 0;              // share of the window's footprint inside the source image (place())
  float src_x0 = 0, src_y0 = 0;    // bounding box of the footprint, source pixels
  float src_x1 = 0, src_y1 = 0;
  bool on_ground = false;          // false: no ground point (the view has none that far)
  float x_m = 0, y_m = 0;          // the ground point, vehicle frame
  float range_m = 0;               // hypot(x, y)
  float bearing_rad = 0;           // atan2(y, x)
};

class DistancePyramid {
 public:
  DistancePyramid() = default;
  DistancePyramid(const DistancePyramid&) = delete;
  DistancePyramid& operator=(const DistancePyramid&) = delete;

  // Sizes the bands for the calibration's image (widths and scales do not depend on the ground,
  // only the rows do). `sat_from`, when given, is an initialised pyramid of the same image size
  // whose summed-area table this one builds in too (build()'s scratch, 2.4 MB at 512x384, dead
  // between builds): the two must never build() at once.
  // @retval kOk, kInvalidArgument (calibration, params: bands, distances, scale < 1, margins; or a
  //         band narrower than one window; a sat_from of another size), kOutOfMemory
  Status init(const StereoCalib& calib, const PyramidParams& params, ImagePool* pool, Error* err,
              const DistancePyramid* sat_from = nullptr);

  // Places the bands on the view's ground (rows and window geometry) without touching pixels.
  // @retval kOk, kInvalidArgument (not initialised, or the view's camera differs in size)
  Status place(const LevelledView& view, Error* err);
  // place() (unless already placed on this view) and then resample: raw Y, U, V and the
  // normalised input of every band.
  // rgb: 3 channels, the calibration's size.
  // @retval kOk, kInvalidArgument
  Status build(ConstImageU8 rgb, const LevelledView& view, Error* err);

  int bands() const { return params_.bands; }
  const BandLayout& band(int k) const { return band_[k]; }
  const PyramidParams& params() const { return params_; }
  int band_rows() const { return kWindowRows + 2 * params_.margin_rows; }
  // Y, U, V as core/color.h, band_rows() x width (margins included).
  const features::PlanarF32& raw_yuv(int k) const { return raw_[k]; }
  // The conv input: normalised (features/input_norm.h), band_rows() x width.
  const features::PlanarF32& input(int k) const { return norm_[k]; }
  // The kWindowRows core rows of the conv input (what conv1 reads).
  features::ConstPlanarF32 core_input(int k) const;
  // Per band pixel: share of its footprint inside the source image, band_rows() x width.
  const features::PlanarF32& coverage(int k) const { return coverage_[k]; }

  int window_count() const { return window_count_; }
  const PyramidWindow& window(int w) const { return windows_[w]; }
  const PyramidWindow* windows() const { return windows_; }

  // The table in the header comment, one line per band, into buf (NUL-terminated).
  // Returns the length, or -1 when cap is too small.
  int format_table(char* buf, int cap) const;

 private:
  void build_sat(ConstImageU8 rgb);
  bool placed_on(const LevelledView& view) const;
  void resample_band(int k, const LevelledView& view);

  PyramidParams params_;
  StereoCalib calib_;
  BandLayout band_[kMaxPyramidBands];
  features::PlanarF32 raw_[kMaxPyramidBands];
  features::PlanarF32 norm_[kMaxPyramidBands];
  features::PlanarF32 coverage_[kMaxPyramidBands];
  features::InputNormalizer normalizer_;
  uint32_t* sat_ = nullptr;  // (width + 1) x (height + 1) x RGB summed-area table (maybe shared: init)
  PyramidWindow* windows_ = nullptr;
  int window_count_ = 0;
  bool ready_ = false;
  bool placed_ = false;
  // The view of the last place(): build() on the same view skips placing again.
  Eigen::Matrix3d placed_H_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d placed_normal_ = Eigen::Vector3d::UnitZ();
  double placed_offset_m_ = 0;
  const StereoCameraModel* placed_model_ = nullptr;
};

}  // namespace lagr::longrange
