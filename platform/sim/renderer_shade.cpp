// The renderer's shading and camera passes: per-pixel materials, light, sky, glare, then the
// camera's blur, tone curve and noise.
#include <cmath>

#include "platform/sim/hash.h"
#include "platform/sim/renderer.h"

namespace lagr::sim {

namespace {

// Light, in the same linear units as the tone curve (1.0 is a bright grey).
constexpr float kSun[3] = {3.2f, 3.05f, 2.8f};
constexpr float kSky[3] = {0.50f, 0.60f, 0.80f};
constexpr float kHorizon[3] = {1.25f, 1.35f, 1.50f};
constexpr float kZenith[3] = {0.35f, 0.60f, 1.15f};
constexpr float kHazeRangeM = 1200.0f;
constexpr float kSunDiscRad = 0.0047f;
constexpr float kCloudHeightM = 1500.0f;
constexpr float kTwigPeriodM = 0.04f;    // the scrub's fine, repeating twig lattice
constexpr float kStemContrast = 1.5f;    // painted stems: albedo x (1 + this x profile)
constexpr float kStemHarmonic = 0.5f;    // the profile's second harmonic (narrower, brighter stems)
constexpr float kCloseFootprintM = Terrain::kCellM;  // below this, ground colour is computed exactly
constexpr float kTwoPi = 6.2831853f;

float clamp01(float v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }

// sin(x) for texture patterns: reduce to [-pi, pi], then Taylor to the 9th power (worst error
// 0.0075 at +-pi, invisible in a texture); a third of libm's time.
float pattern_sin(float x) {
  const float k = std::floor(x * (1.0f / kTwoPi) + 0.5f);
  const float r = x - k * kTwoPi;  // [-pi, pi]
  const float r2 = r * r;
  return r * (1.0f + r2 * (-1.0f / 6 + r2 * (1.0f / 120 + r2 * (-1.0f / 5040 + r2 * (1.0f / 362880)))));
}
float pattern_cos(float x) { return pattern_sin(x + 0.25f * kTwoPi); }
float smoothstep(float a, float b, float v) {
  const float t = clamp01((v - a) / (b - a));
  return t * t * (3 - 2 * t);
}
void mix3(float* out, const float* a, const float* b, float t) {
  for (int c = 0; c < 3; ++c) out[c] = a[c] + t * (b[c] - a[c]);
}

}  // namespace

void StereoRenderer::shade(CameraView* v, bool want_truth, int y_begin, int y_end) {
  const SimWorld& world = *world_;
  const Terrain& terrain = world.terrain();
  const NoiseTile& noise = world.noise();
  const SunShadow& shadow = world.shadow();
  const StaticMesh& mesh = world.mesh();
  const Vec3f sun = world.sun_direction();
  const float S[3] = {sun.x, sun.y, sun.z};
  const float inv_fx = 1.0f / projector_.fx;
  const int w = calib_.width_px;

  for (int y = y_begin; y < y_end; ++y) {
    const float* depth_row = v->target.depth + y * v->target.stride;
    const uint32_t* id_row = v->target.id + y * v->target.stride;
    float* out = v->radiance.row(y - y_begin);
    float* truth_depth = want_truth ? depth_truth_.row(y) : nullptr;
    uint8_t* truth_class = want_truth ? class_truth_.row(y) : nullptr;
    for (int x = 0; x < w; ++x, out += 3) {
      const Eigen::Vector3f d = v->ray0 + static_cast<float>(x) * v->ray_du + static_cast<float>(y) * v->ray_dv;
      const float dlen = d.norm();
      const float V[3] = {d.x() / dlen, d.y() / dlen, d.z() / dlen};
      const float cos_sun = V[0] * S[0] + V[1] * S[1] + V[2] * S[2];
      const float sun_angle2 = 2.0f * (1.0f - cos_sun);  // angle^2, close enough far from the sun too
      // Veiling glare: light the lens scatters from the sun onto every pixel.
      const float glare = 0.30f / (1.0f + sun_angle2 / 0.0036f) + 0.05f / (1.0f + sun_angle2 / 0.25f);
      const float invz = depth_row[x];
      float rgb[3];
      if (invz <= 0) {
        // Sky.
        const float t = std::sqrt(clamp01(V[2]));
        mix3(rgb, kHorizon, kZenith, t);
        if (V[2] > 0.02f) {
          const float k = kCloudHeightM / V[2];
          const float footprint = k * inv_fx / V[2];
          const float c = noise.fbm(V[0] * k, V[1] * k, 900.0f, 5, 0.55f, footprint);
          const float cover = 0.85f * smoothstep(0.15f, 1.1f, c);
          const float cloud[3] = {1.55f + 0.2f * c, 1.55f + 0.2f * c, 1.62f + 0.2f * c};
          mix3(rgb, rgb, cloud, cover);
        }
        const float aureole = 2.2f * std::exp(-std::sqrt(sun_angle2) / 0.07f);
        const float disc = sun_angle2 < kSunDiscRad * kSunDiscRad ? 60.0f : 0.0f;
        for (int c = 0; c < 3; ++c) rgb[c] += aureole * kSun[c] / kSun[0] + disc;
        if (truth_depth) {
          truth_depth[x] = 0;
          truth_class[x] = kClassNone;
        }
      } else {
        const float z = 1.0f / invz;
        const float P[3] = {v->origin_world.x() + z * d.x(), v->origin_world.y() + z * d.y(), v->origin_world.z() + z * d.z()};
        const float range = z * dlen;
        const float pixel_m = z * inv_fx;  // pixel size across the line of sight
        const uint32_t id = id_row[x];
        float n[3] = {0, 0, 1};
        float albedo[3] = {0.2f, 0.2f, 0.2f};
        float lit = 1;
        float sky_vis = 1;
        bool wrap_light = false;  // foliage and grass pass light through
        SimClass cls = kClassGround;
        if (id == kIdTerrain) {
          float gx, gy;
          terrain.gradient(P[0], P[1], &gx, &gy);
          const float inv = 1.0f / std::sqrt(gx * gx + gy * gy + 1);
          n[0] = -gx * inv;
          n[1] = -gy * inv;
          n[2] = inv;
          const float facing = std::fmax(0.15f, std::fabs(n[0] * V[0] + n[1] * V[1] + n[2] * V[2]));
          const float fp = std::fmin(pixel_m / facing, 64.0f);
          const Surface s = fp < kCloseFootprintM ? terrain.surface_at_fine(P[0], P[1]) : terrain.surface_at(P[0], P[1]);
          cls = surface_class(s);
          // Base colour: exact close up, from the albedo mips far away, blended between.
          const float far_t = clamp01(std::log2(fp / kCloseFootprintM) + 1.0f);
          if (far_t < 1) terrain.surface_albedo(s, P[0], P[1], albedo);
          if (far_t > 0) {
            float filtered[3];
            terrain.albedo_filtered(P[0], P[1], fp, filtered);
            mix3(albedo, albedo, filtered, far_t);
          }
          float detail = 0;
          switch (s) {
            case Surface::kShortGrass: detail = 0.38f * noise.fbm(P[0], P[1], 0.5f, 7, 0.62f, fp); break;
            case Surface::kDirt: {
              detail = 0.30f * noise.fbm(P[0], P[1], 1.2f, 8, 0.58f, fp);
              // Pebbles: the brightest and darkest spots of a 2 cm noise.
              const float p = noise.at(P[0] + 40.0f, P[1], 0.02f);
              const float ow = octave_weight(0.02f, fp);
              detail += ow * (0.5f * smoothstep(1.2f, 1.7f, p) - 0.3f * smoothstep(-1.2f, -1.7f, p));
              break;
            }
            case Surface::kGravel: {
              detail = 0.25f * noise.fbm(P[0], P[1], 0.25f, 6, 0.6f, fp);
              detail += 0.40f * octave_weight(0.04f, fp) * std::tanh(1.5f * noise.at(P[0], P[1] + 9.0f, 0.04f));
              detail += 0.25f * octave_weight(0.02f, fp) * noise.at(P[0] + 7.0f, P[1] - 3.0f, 0.02f);
              break;
            }
            case Surface::kForestFloor: {
              detail = 0.40f * noise.fbm(P[0], P[1], 0.8f, 8, 0.6f, fp);
              const float leaf = octave_weight(0.07f, fp) * smoothstep(0.4f, 1.0f, noise.at(P[0] - 5.0f, P[1], 0.07f));
              const float tint[3] = {0.26f, 0.13f, 0.05f};
              mix3(albedo, albedo, tint, 0.5f * leaf);
              break;
            }
            case Surface::kTallGrass: detail = 0.35f * noise.fbm(P[0], P[1], 0.3f, 6, 0.6f, fp); break;
            case Surface::kScrub: detail = 0.40f * noise.fbm(P[0], P[1], 0.4f, 7, 0.6f, fp); break;
          }
          for (int c = 0; c < 3; ++c) albedo[c] *= std::fmax(0.1f, 1.0f + detail);
          lit = shadow.ground_lit(P[0], P[1], fp);
        } else if (id >= kIdBladeBase) {
          const GrassBlade& b = blades_[id - kIdBladeBase];
          n[0] = b.nx;
          n[1] = b.ny;
          n[2] = 0.3f;
          const float inv = 1.0f / std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
          for (float& c : n) c *= inv;
          if (n[0] * V[0] + n[1] * V[1] + n[2] * V[2] > 0) {  // show the side facing the camera
            n[0] = -n[0];
            n[1] = -n[1];
          }
          const float lo[3] = {0.10f, 0.15f, 0.045f}, hi[3] = {0.21f, 0.19f, 0.08f};
          mix3(albedo, lo, hi, b.shade);
          const float up = clamp01((P[2] - b.base[2]) / b.height_m);
          const float streak = 0.2f * noise.at(P[2] * 3.0f + b.shade * 50.0f, b.shade * 80.0f, 0.2f);
          for (float& c : albedo) c *= 1.0f + streak;
          sky_vis = 0.25f + 0.75f * up;  // the stand shades its own lower stems
          lit = shadow.lit(P[0], P[1], P[2]) * (0.35f + 0.65f * up);
          wrap_light = true;
          cls = kClassTallGrass;
        } else {
          const MeshTriangle& tri = mesh.triangles()[id - 1];
          const WorldObject& o = world.objects()[tri.object()];
          const Vec3f nw = mesh.normal(tri);
          n[0] = nw.x;
          n[1] = nw.y;
          n[2] = nw.z;
          const float fp = pixel_m;
          const float var = hash_unit(o.seed);
          switch (tri.part()) {
            case Part::kBark: {
              const float rx = P[0] - o.x_m, ry = P[1] - o.y_m;
              const float rl = std::sqrt(rx * rx + ry * ry) + 1e-6f;
              n[0] = rx / rl;
              n[1] = ry / rl;
              n[2] = 0;
              const float arc = std::atan2(ry, rx) * o.collide_radius_m;
              const float streaks = noise.fbm(arc, P[2] * 0.15f, 0.05f, 5, 0.6f, fp);
              const float base = 0.8f + 0.4f * var;
              albedo[0] = 0.10f * base;
              albedo[1] = 0.075f * base;
              albedo[2] = 0.055f * base;
              for (float& c : albedo) c *= std::fmax(0.2f, 1.0f + 0.45f * streaks);
              cls = kClassTrunk;
              break;
            }
            case Part::kFoliage: {
              const bool conifer = o.kind == WorldObjectKind::kConifer;
              const float a[3] = {0.035f, 0.075f, 0.025f}, b[3] = {0.065f, 0.10f, 0.03f}, c[3] = {0.025f, 0.055f, 0.03f};
              if (conifer) {
                for (int k = 0; k < 3; ++k) albedo[k] = c[k] * (0.85f + 0.3f * var);
              } else {
                mix3(albedo, a, b, var);
              }
              const float leaves = fbm3(noise, P[0], P[1], P[2], 0.35f, 5, 0.7f, fp);
              const float gaps = octave_weight(0.2f, fp) * smoothstep(-0.6f, -1.1f, noise3(noise, P[0], P[1], P[2], 0.2f));
              for (float& k : albedo) k *= std::fmax(0.2f, (1.0f + 0.5f * leaves) * (1.0f - 0.6f * gaps));
              wrap_light = true;
              cls = kClassCanopy;
              break;
            }
            case Part::kRock: {
              const float g = fbm3(noise, P[0], P[1], P[2], 0.4f, 6, 0.6f, fp);
              const float base = 0.85f + 0.3f * var;
              albedo[0] = 0.24f * base;
              albedo[1] = 0.23f * base;
              albedo[2] = 0.21f * base;
              for (float& k : albedo) k *= std::fmax(0.2f, 1.0f + 0.3f * g);
              const float lichen = octave_weight(0.1f, fp) * smoothstep(0.8f, 1.3f, noise3(noise, P[0] + 3, P[1], P[2], 0.1f));
              const float tint[3] = {0.30f, 0.29f, 0.18f};
              mix3(albedo, albedo, tint, lichen);
              cls = kClassRock;
              break;
            }
            case Part::kFenceWood: {
              const float dx = o.x2_m - o.x_m, dy = o.y2_m - o.y_m;
              const float along = (P[0] * dx + P[1] * dy) / (std::sqrt(dx * dx + dy * dy) + 1e-6f);
              const float grain = noise.fbm(along * 0.2f, P[2] * 3.0f + var * 40.0f, 0.08f, 4, 0.6f, fp);
              albedo[0] = 0.28f;
              albedo[1] = 0.22f;
              albedo[2] = 0.15f;
              for (float& k : albedo) k *= std::fmax(0.3f, 1.0f + 0.3f * grain);
              cls = kClassManMade;
              break;
            }
            case Part::kBarrelPaint: {
              if (std::fabs(nw.z) < 0.9f) {
                const float rx = P[0] - o.x_m, ry = P[1] - o.y_m;
                const float rl = std::sqrt(rx * rx + ry * ry) + 1e-6f;
                n[0] = rx / rl;
                n[1] = ry / rl;
                n[2] = 0;
              }
              const float paints[3][3] = {{0.55f, 0.16f, 0.03f}, {0.04f, 0.10f, 0.35f}, {0.25f, 0.11f, 0.05f}};
              const int pi = static_cast<int>(var * 3) % 3;
              const float g = fbm3(noise, P[0], P[1], P[2], 0.3f, 4, 0.6f, fp);
              const float hz = P[2] - o.z_m;
              const float rib = (std::fabs(hz - 0.30f) < 0.02f || std::fabs(hz - 0.59f) < 0.02f) ? 0.7f : 1.0f;
              for (int k = 0; k < 3; ++k) albedo[k] = paints[pi][k] * rib * std::fmax(0.3f, 1.0f + 0.15f * g);
              cls = kClassManMade;
              break;
            }
            case Part::kBrush: {
              const float cz = o.z_m + 0.45f * o.height_m;
              const float rx = P[0] - o.x_m, ry = P[1] - o.y_m, rz = (P[2] - cz) * 0.6f;
              const float rl = std::sqrt(rx * rx + ry * ry + rz * rz) + 1e-6f;
              for (int k = 0; k < 3; ++k) n[k] = 0.1f * n[k] + 0.9f * (k == 0 ? rx : (k == 1 ? ry : rz)) / rl;
              if (n[0] * V[0] + n[1] * V[1] + n[2] * V[2] > 0) {  // the inside wall, seen through a hole
                for (float& c : n) c = -c;
                sky_vis = 0.35f;
              }
              const float a[3] = {0.13f, 0.10f, 0.06f}, b[3] = {0.08f, 0.085f, 0.045f};
              mix3(albedo, a, b, var);
              // Stems: upright, kStemSpacingM apart in rows along the line of sight from the head
              // (as the rasteriser cuts the gaps between them): bright where the stems are. Once
              // the gaps close up with range they are painted here instead, a repeating pattern
              // whose period in the image falls to a few pixels, faded by octave as it nears one.
              const float ux = o.x_m - head_world_.x(), uy = o.y_m - head_world_.y();
              const float ul = std::sqrt(ux * ux + uy * uy) + 1e-6f;
              const float lateral = (rx * -uy + ry * ux) / ul;
              const float bx = o.bound[0] - v->origin_world.x(), by = o.bound[1] - v->origin_world.y(),
                          bz = o.bound[2] - v->origin_world.z();
              const float painted = 1.0f - stem_gaps_open(std::sqrt(bx * bx + by * by + bz * bz), projector_.fx);
              const float q = (kTwoPi / kStemSpacingM) * lateral;  // 0 on a stem's axis
              const float stems = pattern_cos(q) + kStemHarmonic * octave_weight(0.5f * kStemSpacingM, fp) * pattern_cos(2 * q);
              const float sw = painted * octave_weight(kStemSpacingM, fp);
              // Twigs: a fine lattice that repeats every kTwigPeriodM, the same in every bush, in two
              // crossing rows (turned per bush); they wander a little as they rise.
              const float turn = kTwoPi * var;
              const float ct = std::cos(turn), st = std::sin(turn);
              const float along = ct * P[0] + st * P[1], across = -st * P[0] + ct * P[1];
              const float wander = 0.012f * noise.at(P[2] * 2.0f, along + across, 0.3f);
              const float k = kTwoPi / kTwigPeriodM;
              const float lattice = 0.5f * (pattern_sin(k * (along + wander)) + pattern_sin(k * (across - wander)));
              const float tw = octave_weight(kTwigPeriodM, fp);
              // Dark hollows between twig clumps and patches of dry leaves break up the hull.
              const float gaps = octave_weight(0.12f, fp) * smoothstep(0.0f, -0.8f, fbm3(noise, P[0], P[1], P[2], 0.3f, 2, 0.5f, fp));
              const float leaves = octave_weight(0.2f, fp) * smoothstep(0.5f, 1.2f, noise3(noise, P[0] + 5, P[1], P[2], 0.2f));
              const float leaf[3] = {0.09f, 0.10f, 0.04f};
              mix3(albedo, albedo, leaf, 0.6f * leaves);
              for (float& c : albedo) {
                c *= std::fmax(0.1f, (1.0f + 0.7f * tw * lattice + kStemContrast * sw * stems) * (1.0f - 0.75f * gaps));
              }
              wrap_light = true;
              cls = kClassScrub;
              break;
            }
            case Part::kGround:
            case Part::kGrassBlade: break;
          }
          const float nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
          for (float& c : n) c /= nl;
          lit = shadow.lit(P[0] + 0.05f * n[0], P[1] + 0.05f * n[1], P[2] + 0.05f * n[2]);
        }
        float ndl = n[0] * S[0] + n[1] * S[1] + n[2] * S[2];
        ndl = wrap_light ? std::fabs(ndl) * 0.7f + 0.3f * std::fmax(ndl, 0.0f) : std::fmax(ndl, 0.0f);
        const float sky = sky_vis * (0.6f + 0.4f * n[2]);
        const float haze = 1.0f - std::exp(-range / kHazeRangeM);
        for (int c = 0; c < 3; ++c) {
          const float lc = albedo[c] * (kSun[c] * ndl * lit + kSky[c] * sky);
          rgb[c] = lc + haze * (kHorizon[c] - lc);
        }
        if (truth_depth) {
          truth_depth[x] = z;
          truth_class[x] = cls;
        }
      }
      out[0] = rgb[0] + glare;
      out[1] = rgb[1] + 0.95f * glare;
      out[2] = rgb[2] + 0.85f * glare;
    }
  }
}

void StereoRenderer::develop(CameraView* v, bool want_truth, uint32_t frame, uint32_t camera_index) {
  const int w = calib_.width_px, h = calib_.height_px;
  // Each row is shaded into the radiance row, then lens-blurred [1 2 1] / 4 across into the ring
  // (row r in slot r % kBlurRingRows), and down (edges replicate) as the image rows go out: the
  // same sums as whole-image passes, holding only the three rows the vertical taps read.
  int next_row = 0;
  const auto shade_and_blur_row = [&](int r) {
    shade(v, want_truth, r, r + 1);
    const float* s = v->radiance.row(0);
    float* d = v->blur.row(r % kBlurRingRows);
    for (int x = 0; x < w; ++x) {
      const int xl = x > 0 ? x - 1 : 0, xr = x < w - 1 ? x + 1 : w - 1;
      for (int c = 0; c < 3; ++c) d[3 * x + c] = 0.25f * (s[3 * xl + c] + 2.0f * s[3 * x + c] + s[3 * xr + c]);
    }
  };
  const uint32_t seed = hash3(world_->course().seed ^ hash_u32(noise_seed_), frame, camera_index);
  const float gain = v->gain * 512.0f;  // radiance to tone-table index (8 / 4096 per step)
  for (int y = 0; y < h; ++y) {
    const int y_down = y < h - 1 ? y + 1 : h - 1;
    while (next_row <= y_down) shade_and_blur_row(next_row++);
    const float* up = v->blur.row((y > 0 ? y - 1 : 0) % kBlurRingRows);
    const float* mid = v->blur.row(y % kBlurRingRows);
    const float* down = v->blur.row(y_down % kBlurRingRows);
    uint8_t* o = v->image.row(y);
    for (int x = 0; x < w; ++x) {
      const uint32_t bits = hash3(seed, static_cast<uint32_t>(x), static_cast<uint32_t>(y));
      for (int c = 0; c < 3; ++c) {
        const int k = 3 * x + c;
        const float radiance = 0.25f * (up[k] + 2.0f * mid[k] + down[k]);
        float idx = radiance * gain;
        idx = idx < 0 ? 0 : (idx > 4095 ? 4095 : idx);
        // Sensor noise: uniform, 1.5 DN standard deviation, from 10 bits of the pixel's hash.
        const float noise = (static_cast<float>((bits >> (10 * c)) & 1023u) * (1.0f / 1023.0f) - 0.5f) * 5.2f;
        const float val = static_cast<float>(tone_lut_[static_cast<int>(idx)]) + noise;
        o[k] = static_cast<uint8_t>(val < 0 ? 0 : (val > 255 ? 255 : std::lrint(val)));
      }
    }
  }
}

}  // namespace lagr::sim
