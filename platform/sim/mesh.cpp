#include "platform/sim/mesh.h"

#include <cmath>

#include "platform/sim/hash.h"

namespace lagr::sim {

Status StaticMesh::allocate(size_t max_vertices, size_t max_triangles, Error* err) {
  Status s = vertices_.allocate(max_vertices, "object mesh vertices", err);
  if (s != Status::kOk) return s;
  s = triangles_.allocate(max_triangles, "object mesh triangles", err);
  if (s != Status::kOk) return s;
  vertex_count_ = triangle_count_ = 0;
  overflowed_ = false;
  return Status::kOk;
}

bool StaticMesh::add_vertex(float x, float y, float z, uint32_t* index) {
  if (vertex_count_ >= vertices_.size()) {
    overflowed_ = true;
    return false;
  }
  vertices_[vertex_count_] = Vec3f{x, y, z};
  *index = vertex_count_++;
  return true;
}

Vec3f StaticMesh::triangle_normal(const Vec3f& A, const Vec3f& B, const Vec3f& C) {
  const float ux = B.x - A.x, uy = B.y - A.y, uz = B.z - A.z;
  const float vx = C.x - A.x, vy = C.y - A.y, vz = C.z - A.z;
  const float nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(len > 1e-9f)) return Vec3f{0, 0, 0};
  return Vec3f{nx / len, ny / len, nz / len};
}

bool StaticMesh::add_triangle(uint32_t a, uint32_t b, uint32_t c, const Vec3f& inside, Part part, uint32_t object) {
  if (triangle_count_ >= triangles_.size()) {
    overflowed_ = true;
    return false;
  }
  const Vec3f& A = vertices_[a];
  const Vec3f& B = vertices_[b];
  const Vec3f& C = vertices_[c];
  const Vec3f n = triangle_normal(A, B, C);
  if (n.x == 0 && n.y == 0 && n.z == 0) return true;  // degenerate: nothing to draw
  const float ox = (A.x + B.x + C.x) / 3 - inside.x, oy = (A.y + B.y + C.y) / 3 - inside.y,
              oz = (A.z + B.z + C.z) / 3 - inside.z;
  MeshTriangle& t = triangles_[triangle_count_++];
  // Wound (a, c, b) the normal is exactly -n: the cross product's terms swap, its length does not.
  t.v[0] = a;
  if (n.x * ox + n.y * oy + n.z * oz < 0) {
    t.v[1] = c;
    t.v[2] = b;
  } else {
    t.v[1] = b;
    t.v[2] = c;
  }
  t.object_part = object << 8 | static_cast<uint32_t>(part);
  return true;
}

void add_lumpy_hull(StaticMesh* m, Vec3f c, float rx, float ry, float rz, int rings, int sectors, float lump,
                    uint32_t seed, Part part, uint32_t object) {
  const uint32_t first = m->vertex_count();
  uint32_t idx;
  const auto radius_scale = [&](int ring, int sector) {
    return 1.0f + lump * hash_signed(hash3(seed, static_cast<uint32_t>(ring), static_cast<uint32_t>(sector)));
  };
  if (!m->add_vertex(c.x, c.y, c.z + rz * radius_scale(0, 0), &idx)) return;
  for (int r = 1; r < rings; ++r) {
    const float phi = static_cast<float>(M_PI) * r / rings;  // from the top pole
    const float sp = std::sin(phi), cp = std::cos(phi);
    for (int s = 0; s < sectors; ++s) {
      // Odd rings turn half a sector so the quads do not line up into visible meridians.
      const float th = 2.0f * static_cast<float>(M_PI) * (s + 0.5f * (r & 1)) / sectors;
      const float k = radius_scale(r, s);
      if (!m->add_vertex(c.x + k * rx * sp * std::cos(th), c.y + k * ry * sp * std::sin(th), c.z + k * rz * cp, &idx)) {
        return;
      }
    }
  }
  if (!m->add_vertex(c.x, c.y, c.z - rz * radius_scale(rings, 0), &idx)) return;
  const uint32_t top = first, bottom = idx;
  const auto ring_vertex = [&](int r, int s) { return first + 1 + static_cast<uint32_t>((r - 1) * sectors + (s % sectors)); };
  for (int s = 0; s < sectors; ++s) {
    m->add_triangle(top, ring_vertex(1, s), ring_vertex(1, s + 1), c, part, object);
    m->add_triangle(bottom, ring_vertex(rings - 1, s), ring_vertex(rings - 1, s + 1), c, part, object);
  }
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const uint32_t a = ring_vertex(r, s), b = ring_vertex(r, s + 1);
      const uint32_t d = ring_vertex(r + 1, s), e = ring_vertex(r + 1, s + 1);
      m->add_triangle(a, b, e, c, part, object);
      m->add_triangle(a, e, d, c, part, object);
    }
  }
}

void add_cylinder(StaticMesh* m, Vec3f base, float r0, float r1, float height, int sides, bool cap_top, Part part,
                  uint32_t object) {
  const uint32_t first = m->vertex_count();
  uint32_t idx;
  for (int s = 0; s < sides; ++s) {
    const float th = 2.0f * static_cast<float>(M_PI) * s / sides;
    const float cs = std::cos(th), sn = std::sin(th);
    if (!m->add_vertex(base.x + r0 * cs, base.y + r0 * sn, base.z, &idx)) return;
    if (!m->add_vertex(base.x + r1 * cs, base.y + r1 * sn, base.z + height, &idx)) return;
  }
  for (int s = 0; s < sides; ++s) {
    const uint32_t a = first + 2 * s, b = first + 2 * ((s + 1) % sides);
    // The inside point at mid height keeps the side walls facing out.
    const Vec3f inside{base.x, base.y, base.z + 0.5f * height};
    m->add_triangle(a, b, b + 1, inside, part, object);
    m->add_triangle(a, b + 1, a + 1, inside, part, object);
  }
  if (cap_top) {
    uint32_t centre;
    if (!m->add_vertex(base.x, base.y, base.z + height, &centre)) return;
    const Vec3f below{base.x, base.y, base.z};
    for (int s = 0; s < sides; ++s) {
      m->add_triangle(centre, first + 2 * s + 1, first + 2 * ((s + 1) % sides) + 1, below, part, object);
    }
  }
}

void add_cone(StaticMesh* m, Vec3f base, float radius, float height, int sides, Part part, uint32_t object) {
  const uint32_t first = m->vertex_count();
  uint32_t apex, centre, idx;
  if (!m->add_vertex(base.x, base.y, base.z + height, &apex)) return;
  if (!m->add_vertex(base.x, base.y, base.z, &centre)) return;
  for (int s = 0; s < sides; ++s) {
    const float th = 2.0f * static_cast<float>(M_PI) * (s + 0.25f) / sides;
    if (!m->add_vertex(base.x + radius * std::cos(th), base.y + radius * std::sin(th), base.z, &idx)) return;
  }
  const Vec3f inside{base.x, base.y, base.z + 0.25f * height};
  for (int s = 0; s < sides; ++s) {
    const uint32_t a = first + 2 + s, b = first + 2 + (s + 1) % sides;
    m->add_triangle(apex, a, b, inside, part, object);
    m->add_triangle(centre, a, b, inside, part, object);
  }
}

void add_box(StaticMesh* m, Vec3f c, float hx, float hy, float hz, float yaw_rad, Part part, uint32_t object) {
  const float cs = std::cos(yaw_rad), sn = std::sin(yaw_rad);
  const uint32_t first = m->vertex_count();
  uint32_t idx;
  for (int k = 0; k < 8; ++k) {
    const float lx = (k & 1) ? hx : -hx, ly = (k & 2) ? hy : -hy, lz = (k & 4) ? hz : -hz;
    if (!m->add_vertex(c.x + cs * lx - sn * ly, c.y + sn * lx + cs * ly, c.z + lz, &idx)) return;
  }
  // Faces as corner quads (bit patterns of the 8 corners).
  static const int kFaces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : kFaces) {
    m->add_triangle(first + f[0], first + f[1], first + f[2], c, part, object);
    m->add_triangle(first + f[0], first + f[2], first + f[3], c, part, object);
  }
}

}  // namespace lagr::sim
