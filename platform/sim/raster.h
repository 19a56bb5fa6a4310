// A z-buffer triangle rasteriser for the simulated cameras and the sun's shadow map.
//
// Pixels are sampled at integer coordinates (the centre of pixel (i, j) is (i, j), as in
// core/camera_model.h). Vertices snap to 1/256 px and edge functions are exact 64-bit integers
// with the top-left fill rule, so triangles sharing an edge cover every sample along it exactly
// once: a terrain mesh has no cracks. Depth is any value linear in screen space where larger
// means nearer (1/z for a pinhole camera, height toward the sun for the shadow map); 0 is empty.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lagr::sim {

struct DepthTarget {
  float* depth = nullptr;  // width x height, row stride `stride`; 0 = nothing drawn
  uint32_t* id = nullptr;  // optional: the id of the nearest triangle per sample
  int width = 0;
  int height = 0;
  ptrdiff_t stride = 0;
};

struct ScreenVertex {
  float x, y;   // pixels
  float depth;  // > 0, larger is nearer
};

// Holes in a surface, fixed in the world: a sample of a perforated triangle is dropped where
// noise3 at its world point falls below `threshold` (so both cameras of a pair see the same
// holes, and what lies behind shows through them). The world point of sample (x, y) with
// depth value d (= 1/z) is origin + (ray0 + x ray_du + y ray_dv) / d.
class NoiseTile;
struct Perforation {
  const NoiseTile* noise = nullptr;
  float origin[3], ray0[3], ray_du[3], ray_dv[3];
  float wave_m = 0.1f;
  float threshold = -1e9f;
  // Upright stems (stem_k > 0): a sample is also kept where cos(stem_k * lateral) >= stem_keep
  // (on a stem), lateral = (x - stem_x0) * stem_lx + (y - stem_y0) * stem_ly, metres across the
  // stems' rows; and in the gap from stem n to n + 1 unless hash_unit(hash3(stem_seed, n, 0)) is
  // below stem_open, the share of the gaps that are open.
  float stem_k = 0;  // 2 pi / stem spacing, rad/m; 0: no stems
  float stem_keep = 2.0f, stem_open = 0;
  float stem_x0 = 0, stem_y0 = 0, stem_lx = 1, stem_ly = 0;
  uint32_t stem_seed = 0;
};

// Draws one triangle (either winding). Coordinates must lie within +-kGuardBandPx.
void raster_triangle(const DepthTarget& target, const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c,
                     uint32_t id, const Perforation* holes = nullptr);

constexpr float kGuardBandPx = 8000.0f;

// Pinhole projection of camera-frame triangles (x right, y down, z forward, metres), clipped to
// the near plane and to the guard band; depth is 1/z.
struct PinholeProjector {
  float fx = 1, fy = 1, cx = 0, cy = 0;
  int width = 0, height = 0;
  float near_m = 0.05f;

  void draw(const DepthTarget& target, const float a[3], const float b[3], const float c[3], uint32_t id,
            const Perforation* holes = nullptr) const;
};

}  // namespace lagr::sim
