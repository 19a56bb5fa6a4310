// Static triangle meshes of the world's objects, built once at init in world coordinates, and the
// shape builders (lumpy hulls for crowns, bushes and rocks; cylinders, cones, boxes).
//
// Every triangle is wound so that its normal points away from the inside point given when it was
// added: the renderer culls back faces by that normal.
#pragma once

#include <cstdint>

#include "core/status.h"
#include "platform/sim/init_array.h"
#include "platform/sim/material.h"

namespace lagr::sim {

struct Vec3f {
  float x = 0, y = 0, z = 0;
};

// 16 bytes: the normal is not stored but recomputed from the wound vertices (normal()), the
// object and part share a word. The objects' meshes were the world's largest table (12.8 MB of
// 32-byte triangles on wooded-path).
struct MeshTriangle {
  uint32_t v[3];
  uint32_t object_part;  // object index << 8 | part

  uint32_t object() const { return object_part >> 8; }
  Part part() const { return static_cast<Part>(object_part & 0xffu); }
};
static_assert(sizeof(MeshTriangle) == 16, "a triangle is four words");

class StaticMesh {
 public:
  // @retval kOk, kOutOfMemory
  Status allocate(size_t max_vertices, size_t max_triangles, Error* err);

  // Both return false (and add nothing) when the capacity is spent.
  bool add_vertex(float x, float y, float z, uint32_t* index);
  // Winds (a, b, c) so its normal points away from `inside`; drops degenerate triangles.
  bool add_triangle(uint32_t a, uint32_t b, uint32_t c, const Vec3f& inside, Part part, uint32_t object);

  uint32_t vertex_count() const { return vertex_count_; }
  uint32_t triangle_count() const { return triangle_count_; }
  const Vec3f* vertices() const { return vertices_.data(); }
  const MeshTriangle* triangles() const { return triangles_.data(); }
  // A triangle's unit outward normal, world frame: the cross product of its wound edges, the
  // one function add_triangle oriented it with, so every caller gets the same bits.
  Vec3f normal(const MeshTriangle& t) const { return triangle_normal(vertices_[t.v[0]], vertices_[t.v[1]], vertices_[t.v[2]]); }
  // (b - a) x (c - a), normalised; a zero vector when degenerate (length <= 1e-9).
  static Vec3f triangle_normal(const Vec3f& a, const Vec3f& b, const Vec3f& c);
  bool overflowed() const { return overflowed_; }

 private:
  InitArray<Vec3f> vertices_;
  InitArray<MeshTriangle> triangles_;
  uint32_t vertex_count_ = 0, triangle_count_ = 0;
  bool overflowed_ = false;
};

// A closed hull around `centre` with semi-axes (rx, ry, rz): `rings` latitude bands of `sectors`
// quads, each vertex's radius scaled by 1 +- lump (from `seed`). Vertices: 2 + (rings - 1) *
// sectors; triangles: 2 * sectors * (rings - 1).
void add_lumpy_hull(StaticMesh* m, Vec3f centre, float rx, float ry, float rz, int rings, int sectors, float lump,
                    uint32_t seed, Part part, uint32_t object);
// A vertical frustum from `base` (radius r0) to base + height (radius r1), open at both ends
// unless cap_top. Vertices: 2 * sides + cap_top; triangles: 2 * sides + cap_top * sides.
void add_cylinder(StaticMesh* m, Vec3f base, float r0, float r1, float height, int sides, bool cap_top, Part part,
                  uint32_t object);
// A cone with its base disc at `base`. Vertices: sides + 2; triangles: 2 * sides.
void add_cone(StaticMesh* m, Vec3f base, float radius, float height, int sides, Part part, uint32_t object);
// A box of half extents (hx along the heading, hy across, hz up) turned by yaw about z. 8, 12.
void add_box(StaticMesh* m, Vec3f centre, float hx, float hy, float hz, float yaw_rad, Part part, uint32_t object);

}  // namespace lagr::sim
