// The renderer's geometry passes: views, the polar terrain mesh, objects, grass stems.
#include "platform/sim/renderer.h"

#include <cmath>
#include <cstring>

#include "platform/sim/hash.h"

namespace lagr::sim {

namespace {

constexpr float kNearM = 0.05f;
constexpr float kViewMarginRad = 0.09f;     // terrain and grass reach a little past the image edges
constexpr float kGrassLayerM = 0.7f;        // height of the grass tops that replace stems past kGrassRangeM
constexpr float kGrassRampM = 1.0f;         // over which that layer rises from the ground
constexpr float kGrassCellM = 0.1f;         // three stems per cell near the head: 300 per m^2
constexpr int kBladesPerCell = 3;
constexpr float kGrassThinFromM = 4.0f;     // past here stems thin out as 1/range and widen to match
constexpr float kBladeWidthM = 0.02f;
constexpr float kMinObjectPx = 0.7f;        // objects smaller than this on screen are not drawn
constexpr uint32_t kGrassSeedSalt = 0x67726173u;  // "gras"
// Brush is porous: its stems stand in rows with open gaps between them (StereoRenderer::
// kStemSpacingM), and twigs about kTwigWaveM across fill the gaps where noise3 exceeds
// kTwigThreshold (73% of them). Twigs thin out (a pixel would see mostly what lies behind them)
// once they span under two pixels; the gaps close one by one before they do
// (StereoRenderer::stem_gaps_open), and the shader paints the stems instead.
constexpr float kTwigWaveM = 0.03f;
constexpr float kTwigThreshold = -0.6f;

float wrap_pi(float a) {
  while (a > static_cast<float>(M_PI)) a -= 2.0f * static_cast<float>(M_PI);
  while (a < -static_cast<float>(M_PI)) a += 2.0f * static_cast<float>(M_PI);
  return a;
}

}  // namespace

Status RenderScratch::init(int w, int h, Error* err) {
  if (w < 1 || h < 1 || w > 8192 || h > 8192)
    return fail(err, Status::kInvalidArgument, "render scratch: %dx%d px", w, h);
  if (width_ != 0) return fail(err, Status::kInvalidArgument, "render scratch: init called twice");
  const size_t need = 2 * (image_footprint_bytes(w, h, 1, 4) * 2 + image_footprint_bytes(w, 1, 3, 4) +
                           image_footprint_bytes(w, StereoRenderer::kBlurRingRows, 3, 4)) +
                      4096;
  Status s = pool_.init(need, err);
  if (s != Status::kOk) return s;
  for (int i = 0; i < 2; ++i) {
    if ((s = pool_.alloc(w, h, 1, &depth_[i], err)) != Status::kOk) return s;
    if ((s = pool_.alloc(w, h, 1, &id_[i], err)) != Status::kOk) return s;
    if ((s = pool_.alloc(w, 1, 3, &radiance_[i], err)) != Status::kOk) return s;
    if ((s = pool_.alloc(w, StereoRenderer::kBlurRingRows, 3, &blur_[i], err)) != Status::kOk) return s;
  }
  const size_t verts = static_cast<size_t>(StereoRenderer::kRings + 1) * (StereoRenderer::kSpokes + 1) * 3;
  if ((s = mesh_world_.allocate(verts, "terrain mesh", err)) != Status::kOk) return s;
  for (int i = 0; i < 2; ++i) {
    if ((s = mesh_camera_[i].allocate(verts, "terrain mesh", err)) != Status::kOk) return s;
    if ((s = mesh_outside_[i].allocate(verts / 3, "terrain mesh", err)) != Status::kOk) return s;
  }
  if ((s = blades_.allocate(StereoRenderer::kMaxBlades, "grass stems", err)) != Status::kOk) return s;
  width_ = w;
  height_ = h;
  return Status::kOk;
}

Status StereoRenderer::init(const SimWorld* world, const StereoCalib& calib, Error* err, RenderScratch* shared) {
  Status s = validate_stereo_calib(calib, err);
  if (s != Status::kOk) return s;
  world_ = world;
  calib_ = calib;
  projector_.fx = static_cast<float>(calib.fx_px);
  projector_.fy = static_cast<float>(calib.fy_px);
  projector_.cx = static_cast<float>(calib.cx_px);
  projector_.cy = static_cast<float>(calib.cy_px);
  projector_.width = calib.width_px;
  projector_.height = calib.height_px;
  projector_.near_m = kNearM;
  const int w = calib.width_px, h = calib.height_px;
  RenderScratch* sc = shared;
  if (sc == nullptr) {
    if ((s = own_scratch_.init(w, h, err)) != Status::kOk) return s;
    sc = &own_scratch_;
  } else if (sc->width() != w || sc->height() != h) {
    return fail(err, Status::kInvalidArgument, "renderer: shared scratch is %dx%d, the camera %dx%d", sc->width(),
                sc->height(), w, h);
  }
  const size_t need = 2 * image_footprint_bytes(w, h, 3, 1) + image_footprint_bytes(w, h, 1, 4) +
                      image_footprint_bytes(w, h, 1, 1) + 4096;
  if ((s = pool_.init(need, err)) != Status::kOk) return s;
  for (int i = 0; i < 2; ++i) {
    CameraView& v = views_[i];
    v.target.depth = sc->depth_[i].data;
    v.target.id = reinterpret_cast<uint32_t*>(sc->id_[i].data);
    v.target.width = w;
    v.target.height = h;
    v.target.stride = sc->depth_[i].stride;
    v.radiance = sc->radiance_[i];
    v.blur = sc->blur_[i];
    v.mesh_camera = sc->mesh_camera_[i].data();
    v.mesh_outside = sc->mesh_outside_[i].data();
    if ((s = pool_.alloc(w, h, 3, &v.image, err)) != Status::kOk) return s;
  }
  views_[0].gain = 1.0f;
  views_[1].gain = 1.015f;
  if ((s = pool_.alloc(w, h, 1, &depth_truth_, err)) != Status::kOk) return s;
  if ((s = pool_.alloc(w, h, 1, &class_truth_, err)) != Status::kOk) return s;
  mesh_world_ = sc->mesh_world_.data();
  blades_ = sc->blades_.data();
  // Tone curve: 1 - exp(-k L) (a soft shoulder, like film), then the sRGB-like gamma 1/2.2.
  for (int i = 0; i < 4096; ++i) {
    const float radiance = i * (8.0f / 4096.0f);
    const float v = 1.0f - std::exp(-1.4f * radiance);
    tone_lut_[i] = static_cast<uint8_t>(std::lrint(255.0f * std::pow(v, 1.0f / 2.2f)));
  }
  return Status::kOk;
}

void StereoRenderer::setup_view(CameraView* v, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f R_wc = T.linear().cast<float>();
  v->R_cam_from_world = R_wc.transpose();
  v->origin_world = T.translation().cast<float>();
  const float fx = projector_.fx, fy = projector_.fy, cx = projector_.cx, cy = projector_.cy;
  v->ray0 = R_wc * Eigen::Vector3f(-cx / fx, -cy / fy, 1.0f);
  v->ray_du = R_wc.col(0) / fx;
  v->ray_dv = R_wc.col(1) / fy;
  // Side planes through the outer pixel edges, normals pointing inward.
  const float a = (-0.5f - cx) / fx, b = (calib_.width_px - 0.5f - cx) / fx;
  const float c = (-0.5f - cy) / fy, d = (calib_.height_px - 0.5f - cy) / fy;
  const float n[4][3] = {{1, 0, -a}, {-1, 0, b}, {0, 1, -c}, {0, -1, d}};
  for (int i = 0; i < 4; ++i) {
    const float len = std::sqrt(n[i][0] * n[i][0] + n[i][1] * n[i][1] + n[i][2] * n[i][2]);
    for (int k = 0; k < 3; ++k) v->planes[i][k] = n[i][k] / len;
  }
  v->holes.noise = &world_->noise();
  v->holes.wave_m = kTwigWaveM;
  for (int k = 0; k < 3; ++k) {
    v->holes.origin[k] = v->origin_world[k];
    v->holes.ray0[k] = v->ray0[k];
    v->holes.ray_du[k] = v->ray_du[k];
    v->holes.ray_dv[k] = v->ray_dv[k];
  }
  const size_t n_px = static_cast<size_t>(v->target.stride) * v->target.height;
  memset(v->target.depth, 0, n_px * sizeof(float));
  memset(v->target.id, 0, n_px * sizeof(uint32_t));
}

void StereoRenderer::build_terrain_mesh(const Eigen::Vector3f& head, float axis_yaw, float half_span) {
  const Terrain& terrain = world_->terrain();
  const float q = std::pow(kMaxRangeM / kMinRangeM, 1.0f / kRings);
  const float dtheta = 2.0f * half_span / kSpokes;
  float cs[kSpokes + 1], sn[kSpokes + 1];
  for (int j = 0; j <= kSpokes; ++j) {
    const float th = axis_yaw - half_span + dtheta * j;
    cs[j] = std::cos(th);
    sn[j] = std::sin(th);
  }
  float* out = mesh_world_;
  float r = kMinRangeM;
  for (int i = 0; i <= kRings; ++i, r *= q) {
    // The mip level whose spacing matches this ring's cells.
    const float spacing = std::fmax(r * (q - 1.0f), r * dtheta);
    int level = static_cast<int>(std::floor(std::log2(spacing / Terrain::kCellM)));
    if (level < 0) level = 0;
    const float raise = r <= kGrassRangeM ? 0.0f : kGrassLayerM * std::fmin(1.0f, (r - kGrassRangeM) / kGrassRampM);
    for (int j = 0; j <= kSpokes; ++j, out += 3) {
      const float x = head.x() + r * cs[j], y = head.y() + r * sn[j];
      float z = terrain.height_level_m(x, y, level);
      if (raise > 0 && terrain.surface_at(x, y) == Surface::kTallGrass) z += raise;
      out[0] = x;
      out[1] = y;
      out[2] = z;
    }
  }
}

void StereoRenderer::draw_terrain(CameraView* v) {
  const size_t n = static_cast<size_t>(kRings + 1) * (kSpokes + 1);
  const Eigen::Matrix3f& R = v->R_cam_from_world;
  const float* in = mesh_world_;
  float* out = v->mesh_camera;
  uint8_t* outside = v->mesh_outside;
  for (size_t k = 0; k < n; ++k, in += 3, out += 3) {
    const Eigen::Vector3f p = R * (Eigen::Vector3f(in[0], in[1], in[2]) - v->origin_world);
    out[0] = p.x();
    out[1] = p.y();
    out[2] = p.z();
    // Which side planes of the view the vertex lies beyond (bit per plane), and behind (bit 4).
    uint8_t code = p.z() < kNearM ? 16 : 0;
    for (int q = 0; q < 4; ++q) {
      if (v->planes[q][0] * p.x() + v->planes[q][1] * p.y() + v->planes[q][2] * p.z() < 0) code |= static_cast<uint8_t>(1 << q);
    }
    outside[k] = code;
  }
  const float* m = v->mesh_camera;
  const int row = kSpokes + 1;
  uint32_t drawn = 0;
  for (int i = 0; i < kRings; ++i) {
    for (int j = 0; j < kSpokes; ++j) {
      const float* a = m + (static_cast<size_t>(i) * row + j) * 3;
      const float* b = a + 3;
      const float* c = a + row * 3;
      const float* d = c + 3;
      // Cells wholly beyond one plane of the view (or behind the camera) cannot show.
      const size_t k = static_cast<size_t>(i) * row + j;
      if (outside[k] & outside[k + 1] & outside[k + row] & outside[k + row + 1]) continue;
      projector_.draw(v->target, a, b, d, kIdTerrain);
      projector_.draw(v->target, a, d, c, kIdTerrain);
      drawn += 2;
    }
  }
  v->terrain_triangles += drawn;
}

void StereoRenderer::draw_objects(CameraView* v) {
  const Eigen::Matrix3f& R = v->R_cam_from_world;
  const StaticMesh& mesh = world_->mesh();
  const WorldObject* objects = world_->objects();
  float cam[128 * 3];
  for (int oi = 0; oi < world_->object_count(); ++oi) {
    const WorldObject& o = objects[oi];
    const Eigen::Vector3f c = R * (Eigen::Vector3f(o.bound[0], o.bound[1], o.bound[2]) - v->origin_world);
    const float r = o.bound[3];
    if (c.z() < kNearM - r || c.z() > kMaxRangeM + r) continue;
    bool outside = false;
    for (int p = 0; p < 4 && !outside; ++p) {
      outside = v->planes[p][0] * c.x() + v->planes[p][1] * c.y() + v->planes[p][2] * c.z() < -r;
    }
    if (outside) continue;
    const float dist = c.norm();
    if (dist > r && projector_.fx * r / dist < kMinObjectPx) continue;
    const int lod = dist - r > kLodSwitchM ? 1 : 0;
    const uint32_t nv = o.vertex_count[lod];
    if (nv > 128) continue;  // never: the builders stay far below this
    const Vec3f* wv = mesh.vertices() + o.first_vertex[lod];
    for (uint32_t k = 0; k < nv; ++k) {
      const Eigen::Vector3f p = R * (Eigen::Vector3f(wv[k].x, wv[k].y, wv[k].z) - v->origin_world);
      cam[3 * k] = p.x();
      cam[3 * k + 1] = p.y();
      cam[3 * k + 2] = p.z();
    }
    // Bushes near enough for the gaps between their stems to show are drawn porous, inside walls
    // included. The stems' rows run along the line of sight from the head to the bush (both eyes
    // share it, so the pair sees one world): a stand of upright stems shows upright lines from
    // every side, and so does this, at the spacing's period in the image.
    const Perforation* holes = nullptr;
    const float open = o.kind == WorldObjectKind::kBush ? stem_gaps_open(dist, projector_.fx) : 0.0f;
    if (open > 0) {
      v->holes.stem_k = 6.2831853f / kStemSpacingM;
      v->holes.stem_keep = kStemKeepCos;
      v->holes.stem_open = open;
      v->holes.stem_seed = o.seed;
      const float ux = o.x_m - head_world_.x(), uy = o.y_m - head_world_.y();
      const float ul = std::sqrt(ux * ux + uy * uy) + 1e-6f;
      v->holes.stem_x0 = o.x_m;
      v->holes.stem_y0 = o.y_m;
      v->holes.stem_lx = -uy / ul;
      v->holes.stem_ly = ux / ul;
      // Twigs in the gaps: none (noise never rises 3 sigma high) to kTwigThreshold as they resolve.
      const float twigs = (kTwigWaveM * projector_.fx / dist - 2.0f) * 0.5f;
      const float t = twigs <= 0 ? 0.0f : (twigs < 1 ? twigs : 1.0f);
      v->holes.threshold = 3.0f + t * (kTwigThreshold - 3.0f);
      holes = &v->holes;
    }
    const MeshTriangle* tris = mesh.triangles() + o.first_tri[lod];
    for (uint32_t t = 0; t < o.tri_count[lod]; ++t) {
      const MeshTriangle& tri = tris[t];
      const float* a = cam + 3 * (tri.v[0] - o.first_vertex[lod]);
      const float* b = cam + 3 * (tri.v[1] - o.first_vertex[lod]);
      const float* d = cam + 3 * (tri.v[2] - o.first_vertex[lod]);
      // Back faces (the outward normal points away from the camera at the origin) are hidden,
      // except inside porous brush.
      const Vec3f nw = mesh.normal(tri);
      const Eigen::Vector3f n = R * Eigen::Vector3f(nw.x, nw.y, nw.z);
      if (!holes && n.x() * a[0] + n.y() * a[1] + n.z() * a[2] >= 0) continue;
      projector_.draw(v->target, a, b, d, 1u + o.first_tri[lod] + t, holes);
    }
    v->object_triangles += o.tri_count[lod];
    ++v->objects_drawn;
  }
}

void StereoRenderer::build_blades(const Eigen::Vector3f& head, float axis_yaw, float half_span) {
  const Terrain& terrain = world_->terrain();
  const uint32_t seed = world_->course().seed ^ kGrassSeedSalt;
  blade_count_ = 0;
  const float range = kGrassRangeM;
  const int i0 = static_cast<int>(std::floor((head.x() - range) / kGrassCellM));
  const int i1 = static_cast<int>(std::ceil((head.x() + range) / kGrassCellM));
  const int j0 = static_cast<int>(std::floor((head.y() - range) / kGrassCellM));
  const int j1 = static_cast<int>(std::ceil((head.y() + range) / kGrassCellM));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const float cx = (i + 0.5f) * kGrassCellM, cy = (j + 0.5f) * kGrassCellM;
      const float dx = cx - head.x(), dy = cy - head.y();
      const float d2 = dx * dx + dy * dy;
      if (d2 > range * range) continue;
      const float d = std::sqrt(d2);
      // Stems close to the head may stand behind the bearing of the view; keep a margin there.
      if (d > 1.5f && std::fabs(wrap_pi(std::atan2(dy, dx) - axis_yaw)) > half_span + 0.3f / d) continue;
      if (terrain.surface_at(cx, cy) != Surface::kTallGrass) continue;
      const float thin = d > kGrassThinFromM ? kGrassThinFromM / d : 1.0f;
      for (int k = 0; k < kBladesPerCell; ++k) {
        const uint32_t h = hash3(seed, static_cast<uint32_t>(i) * 2654435761u + static_cast<uint32_t>(j), static_cast<uint32_t>(k));
        // Keep a fixed subset as range grows (the same stems, frame after frame).
        if (hash_unit(hash_u32(h)) >= thin) continue;
        const float x = (i + hash_unit(h)) * kGrassCellM;
        const float y = (j + hash_unit(hash_u32(h ^ 0x51u))) * kGrassCellM;
        if (terrain.surface_at(x, y) != Surface::kTallGrass) continue;
        if (blade_count_ == kMaxBlades) return;
        GrassBlade& b = blades_[blade_count_++];
        b.base[0] = x;
        b.base[1] = y;
        b.base[2] = terrain.height_m(x, y) - 0.03f;
        b.height_m = 0.6f + 0.5f * hash_unit(hash_u32(h ^ 0x77u));
        const float yaw = 6.2831853f * hash_unit(hash_u32(h ^ 0x99u));
        const float half_w = 0.5f * kBladeWidthM / thin * (0.7f + 0.6f * hash_unit(hash_u32(h ^ 0x1234u)));
        b.wx = half_w * std::cos(yaw);
        b.wy = half_w * std::sin(yaw);
        b.nx = -std::sin(yaw);
        b.ny = std::cos(yaw);
        const float lean_dir = 6.2831853f * hash_unit(hash_u32(h ^ 0x4242u));
        const float lean = b.height_m * (0.1f + 0.3f * hash_unit(hash_u32(h ^ 0x5151u)));
        b.lean[0] = lean * std::cos(lean_dir);
        b.lean[1] = lean * std::sin(lean_dir);
        b.shade = hash_unit(hash_u32(h ^ 0x6161u));
      }
    }
  }
}

void StereoRenderer::draw_blades(CameraView* v) {
  const Eigen::Matrix3f& R = v->R_cam_from_world;
  for (int k = 0; k < blade_count_; ++k) {
    const GrassBlade& b = blades_[k];
    // base left/right, middle left/right (the stem bends: a third of its lean at half height), tip
    const float mid_x = b.base[0] + 0.3f * b.lean[0], mid_y = b.base[1] + 0.3f * b.lean[1];
    const float mid_z = b.base[2] + 0.55f * b.height_m;
    const Eigen::Vector3f w_pts[5] = {
        {b.base[0] - b.wx, b.base[1] - b.wy, b.base[2]},
        {b.base[0] + b.wx, b.base[1] + b.wy, b.base[2]},
        {mid_x - 0.7f * b.wx, mid_y - 0.7f * b.wy, mid_z},
        {mid_x + 0.7f * b.wx, mid_y + 0.7f * b.wy, mid_z},
        {b.base[0] + b.lean[0], b.base[1] + b.lean[1], b.base[2] + b.height_m},
    };
    float c[5][3];
    bool any_front = false;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3f p = R * (w_pts[i] - v->origin_world);
      c[i][0] = p.x();
      c[i][1] = p.y();
      c[i][2] = p.z();
      any_front |= p.z() > kNearM;
    }
    if (!any_front) continue;
    const uint32_t id = kIdBladeBase + static_cast<uint32_t>(k);
    projector_.draw(v->target, c[0], c[1], c[3], id);
    projector_.draw(v->target, c[0], c[3], c[2], id);
    projector_.draw(v->target, c[2], c[3], c[4], id);
  }
}

Status StereoRenderer::set_parallel_eyes(bool on, Error* err) {
  if (on) {
    const Status s = eyes_.start(err);
    if (s != Status::kOk) return s;
  }
  parallel_ = on;
  return Status::kOk;
}

// One eye: it reads the frame's shared terrain mesh and blades and writes only its own view (the
// left eye also the truth images).
void StereoRenderer::render_eye(int ci) {
  CameraView* v = &views_[ci];
  v->terrain_triangles = v->object_triangles = v->objects_drawn = 0;
  draw_terrain(v);
  draw_objects(v);
  draw_blades(v);
  develop(v, ci == 0, frame_, static_cast<uint32_t>(ci));  // shades row by row as it goes
}

Status StereoRenderer::render(const Eigen::Isometry3d& T_world_from_left, uint32_t frame, RenderedPair* out, Error* err) {
  if (!T_world_from_left.matrix().allFinite()) return fail(err, Status::kInvalidArgument, "render: the camera pose is not finite");
  stats_ = RenderStats();
  Eigen::Isometry3d T_right = T_world_from_left;
  T_right.translation() += T_world_from_left.linear() * Eigen::Vector3d(calib_.baseline_m, 0, 0);
  setup_view(&views_[0], T_world_from_left);
  setup_view(&views_[1], T_right);

  // The head's ground footprint and the bearings its two cameras cover.
  const Eigen::Vector3f head = 0.5f * (views_[0].origin_world + views_[1].origin_world);
  const Eigen::Vector3f axis = views_[0].R_cam_from_world.row(2).transpose();  // optical axis, world
  const float axis_yaw = std::atan2(axis.y(), axis.x());
  float half_span = 0;
  for (const CameraView& v : views_) {
    const float us[3] = {-0.5f, 0.5f * calib_.width_px, calib_.width_px - 0.5f};
    const float vs[3] = {-0.5f, 0.5f * calib_.height_px, calib_.height_px - 0.5f};
    for (float u : us) {
      for (float vv : vs) {
        const Eigen::Vector3f d = v.ray0 + u * v.ray_du + vv * v.ray_dv;
        half_span = std::fmax(half_span, std::fabs(wrap_pi(std::atan2(d.y(), d.x()) - axis_yaw)));
      }
    }
  }
  half_span = std::fmin(half_span + kViewMarginRad, 1.75f);
  build_terrain_mesh(head, axis_yaw, half_span);
  build_blades(head, axis_yaw, half_span);
  stats_.grass_blades = static_cast<uint32_t>(blade_count_);

  frame_ = frame;
  head_world_ = head;
  if (parallel_) {
    eyes_.post(&StereoRenderer::eye_job, this, 1);
    render_eye(0);
    eyes_.wait();
  } else {
    render_eye(0);
    render_eye(1);
  }
  for (const CameraView& v : views_) {
    stats_.terrain_triangles += v.terrain_triangles;
    stats_.object_triangles += v.object_triangles;
    stats_.objects_drawn += v.objects_drawn;
  }
  out->left = views_[0].image;
  out->right = views_[1].image;
  out->depth_m = depth_truth_;
  out->classes = class_truth_;
  return Status::kOk;
}

}  // namespace lagr::sim
