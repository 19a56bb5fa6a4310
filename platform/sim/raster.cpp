#include "platform/sim/raster.h"

#include "platform/sim/hash.h"
#include "platform/sim/noise.h"

#include <cmath>
#include <initializer_list>

namespace lagr::sim {

namespace {

constexpr int kSubpixelBits = 8;
constexpr float kSubpixel = 1 << kSubpixelBits;

inline int64_t snap(float v) { return static_cast<int64_t>(std::lrint(v * kSubpixel)); }
inline int64_t ceil_div_pixel(int64_t v) { return -((-v) >> kSubpixelBits); }  // ceil(v / 256)
inline int64_t floor_div_pixel(int64_t v) { return v >> kSubpixelBits; }

}  // namespace

namespace {

inline bool keep_sample(const Perforation* h, int64_t x, int64_t y, float depth) {
  if (h == nullptr) return true;
  const float fx = static_cast<float>(x), fy = static_cast<float>(y), z = 1.0f / depth;
  const float px = h->origin[0] + z * (h->ray0[0] + fx * h->ray_du[0] + fy * h->ray_dv[0]);
  const float py = h->origin[1] + z * (h->ray0[1] + fx * h->ray_du[1] + fy * h->ray_dv[1]);
  const float pz = h->origin[2] + z * (h->ray0[2] + fx * h->ray_du[2] + fy * h->ray_dv[2]);
  if (h->stem_k > 0) {
    const float phase = h->stem_k * ((px - h->stem_x0) * h->stem_lx + (py - h->stem_y0) * h->stem_ly);
    if (std::cos(phase) >= h->stem_keep) return true;  // on a stem
    const int32_t gap = static_cast<int32_t>(std::floor(phase * (1.0f / 6.2831853f)));
    if (hash_unit(hash3(h->stem_seed, static_cast<uint32_t>(gap), 0)) >= h->stem_open) return true;  // a closed gap
  }
  return noise3(*h->noise, px, py, pz, h->wave_m) >= h->threshold;
}

}  // namespace

void raster_triangle(const DepthTarget& t, const ScreenVertex& va, const ScreenVertex& vb, const ScreenVertex& vc,
                     uint32_t id, const Perforation* holes) {
  int64_t ax = snap(va.x), ay = snap(va.y), bx = snap(vb.x), by = snap(vb.y), cx = snap(vc.x), cy = snap(vc.y);
  float za = va.depth, zb = vb.depth, zc = vc.depth;
  int64_t area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  if (area == 0) return;
  if (area < 0) {  // make the winding positive: swap b and c
    int64_t tx = bx, ty = by;
    bx = cx;
    by = cy;
    cx = tx;
    cy = ty;
    const float tz = zb;
    zb = zc;
    zc = tz;
    area = -area;
  }
  int64_t x0 = ceil_div_pixel(ax < bx ? (ax < cx ? ax : cx) : (bx < cx ? bx : cx));
  int64_t x1 = floor_div_pixel(ax > bx ? (ax > cx ? ax : cx) : (bx > cx ? bx : cx));
  int64_t y0 = ceil_div_pixel(ay < by ? (ay < cy ? ay : cy) : (by < cy ? by : cy));
  int64_t y1 = floor_div_pixel(ay > by ? (ay > cy ? ay : cy) : (by > cy ? by : cy));
  if (x0 < 0) x0 = 0;
  if (y0 < 0) y0 = 0;
  if (x1 > t.width - 1) x1 = t.width - 1;
  if (y1 > t.height - 1) y1 = t.height - 1;
  if (x0 > x1 || y0 > y1) return;

  // Edge p -> q: E(s) = (qx - px)(sy - py) - (qy - py)(sx - px), positive inside. Samples on an
  // edge belong to the triangle only for top edges (dy == 0, dx > 0) and left edges (dy < 0).
  struct Edge {
    int64_t row, step_x, step_y;
  };
  const auto make_edge = [&](int64_t px, int64_t py, int64_t qx, int64_t qy) {
    const int64_t dx = qx - px, dy = qy - py;
    const bool top_left = (dy == 0 && dx > 0) || dy < 0;
    const int64_t sx = x0 << kSubpixelBits, sy = y0 << kSubpixelBits;
    Edge e;
    e.row = dx * (sy - py) - dy * (sx - px) - (top_left ? 0 : 1);
    e.step_x = -dy * static_cast<int64_t>(kSubpixel);
    e.step_y = dx * static_cast<int64_t>(kSubpixel);
    return e;
  };
  Edge e0 = make_edge(bx, by, cx, cy);
  Edge e1 = make_edge(cx, cy, ax, ay);
  Edge e2 = make_edge(ax, ay, bx, by);

  // The depth plane through the snapped vertices.
  const float fax = ax / kSubpixel, fay = ay / kSubpixel;
  const float ux = (bx - ax) / kSubpixel, uy = (by - ay) / kSubpixel;
  const float vx = (cx - ax) / kSubpixel, vy = (cy - ay) / kSubpixel;
  const float inv_det = 1.0f / (ux * vy - vx * uy);
  const float dzdx = ((zb - za) * vy - (zc - za) * uy) * inv_det;
  const float dzdy = ((zc - za) * ux - (zb - za) * vx) * inv_det;
  const float z_origin = za + dzdx * (static_cast<float>(x0) - fax) + dzdy * (static_cast<float>(y0) - fay);

  const int64_t last = x1 - x0;
  // Narrow triangles (most of them) test every sample; wide ones find each row's span by division.
  const bool narrow = last < 12;
  const Edge* edges[3] = {&e0, &e1, &e2};
  double inv_step[3];
  for (int q = 0; q < 3; ++q) inv_step[q] = edges[q]->step_x != 0 ? 1.0 / static_cast<double>(edges[q]->step_x) : 0.0;
  for (int64_t y = y0; y <= y1; ++y) {
    float* depth = t.depth + y * t.stride + x0;
    uint32_t* ids = t.id ? t.id + y * t.stride + x0 : nullptr;
    const float zrow = z_origin + dzdy * static_cast<float>(y - y0);
    if (narrow) {
      int64_t w0 = e0.row, w1 = e1.row, w2 = e2.row;
      for (int64_t k = 0; k <= last; ++k) {
        if ((w0 | w1 | w2) >= 0) {
          const float z = zrow + dzdx * static_cast<float>(k);
          if (z > depth[k] && keep_sample(holes, x0 + k, y, z)) {
            depth[k] = z;
            if (ids) ids[k] = id;
          }
        }
        w0 += e0.step_x;
        w1 += e1.step_x;
        w2 += e2.step_x;
      }
    } else {
      // Each edge value grows by step_x per pixel, so it is inside from (or up to) one column;
      // the span is the intersection over the three edges.
      int64_t lo = 0, hi = last;
      for (int q = 0; q < 3; ++q) {
        const Edge& e = *edges[q];
        const int64_t w = e.row, s = e.step_x;
        if (s == 0) {
          if (w < 0) hi = -1;
        } else if (s > 0) {
          if (w < 0) {
            // First k with w + k s >= 0: estimated in double, then made exact.
            int64_t k = static_cast<int64_t>(std::ceil(static_cast<double>(-w) * inv_step[q]));
            while (w + k * s < 0) ++k;
            while (k > 0 && w + (k - 1) * s >= 0) --k;
            if (k > lo) lo = k;
          }
        } else if (w < 0) {
          hi = -1;
        } else {
          // Last k with w + k s >= 0.
          int64_t k = static_cast<int64_t>(std::floor(static_cast<double>(w) * -inv_step[q]));
          while (k >= 0 && w + k * s < 0) --k;
          while (w + (k + 1) * s >= 0) ++k;
          if (k < hi) hi = k;
        }
      }
      for (int64_t k = lo; k <= hi; ++k) {
        const float z = zrow + dzdx * static_cast<float>(k);
        if (z > depth[k] && keep_sample(holes, x0 + k, y, z)) {
          depth[k] = z;
          if (ids) ids[k] = id;
        }
      }
    }
    e0.row += e0.step_y;
    e1.row += e1.step_y;
    e2.row += e2.step_y;
  }
}

namespace {

struct ClipVertex {
  float x, y, z;
};

// Keeps the part of the polygon where dot(plane, (x, y, z, 1)) >= 0 (Sutherland-Hodgman).
int clip_polygon(const ClipVertex* in, int n, const float plane[4], ClipVertex* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& p = in[i];
    const ClipVertex& q = in[(i + 1) % n];
    const float dp = plane[0] * p.x + plane[1] * p.y + plane[2] * p.z + plane[3];
    const float dq = plane[0] * q.x + plane[1] * q.y + plane[2] * q.z + plane[3];
    if (dp >= 0) out[m++] = p;
    if ((dp >= 0) != (dq >= 0)) {
      const float t = dp / (dp - dq);
      out[m++] = {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.z + t * (q.z - p.z)};
    }
  }
  return m;
}

}  // namespace

void PinholeProjector::draw(const DepthTarget& target, const float a[3], const float b[3], const float c[3],
                            uint32_t id, const Perforation* holes) const {
  if (a[2] < near_m && b[2] < near_m && c[2] < near_m) return;
  const float kx_hi = (kGuardBandPx - cx) / fx, kx_lo = (kGuardBandPx + cx) / fx;
  const float ky_hi = (kGuardBandPx - cy) / fy, ky_lo = (kGuardBandPx + cy) / fy;
  const auto inside_band = [&](const float p[3]) {
    return p[2] >= near_m && p[0] <= kx_hi * p[2] && -p[0] <= kx_lo * p[2] && p[1] <= ky_hi * p[2] &&
           -p[1] <= ky_lo * p[2];
  };
  const auto project = [&](const ClipVertex& p) {
    const float iz = 1.0f / p.z;
    return ScreenVertex{cx + fx * p.x * iz, cy + fy * p.y * iz, iz};
  };
  if (inside_band(a) && inside_band(b) && inside_band(c)) {
    raster_triangle(target, project({a[0], a[1], a[2]}), project({b[0], b[1], b[2]}), project({c[0], c[1], c[2]}), id,
                    holes);
    return;
  }
  // Clip against the near plane and the four guard-band planes (slightly inside, so rounding
  // cannot push a clipped vertex out again).
  const float shrink = 0.999f;
  const float planes[5][4] = {
      {0, 0, 1, -near_m},
      {-1, 0, kx_hi * shrink, 0},
      {1, 0, kx_lo * shrink, 0},
      {0, -1, ky_hi * shrink, 0},
      {0, 1, ky_lo * shrink, 0},
  };
  ClipVertex buf[2][16];
  buf[0][0] = {a[0], a[1], a[2]};
  buf[0][1] = {b[0], b[1], b[2]};
  buf[0][2] = {c[0], c[1], c[2]};
  int n = 3, cur = 0;
  for (const auto& plane : planes) {
    n = clip_polygon(buf[cur], n, plane, buf[1 - cur]);
    cur = 1 - cur;
    if (n < 3) return;
  }
  const ScreenVertex s0 = project(buf[cur][0]);
  for (int i = 1; i + 1 < n; ++i) raster_triangle(target, s0, project(buf[cur][i]), project(buf[cur][i + 1]), id, holes);
}

}  // namespace lagr::sim
