// The simulated world built from a course: terrain, objects with their meshes, the sun and its
// shadows, and the collision queries the vehicle asks. Built once by init(); read-only after, so
// several cameras and the vehicle can share it.
//
// Objects: trees (trunk + lumpy crown), conifers (trunk + three cones), rocks (lumpy, part buried),
// barrels (55-gallon drums), bushes (lumpy hulls) and fence spans (post + two rails). Bushes grow
// by themselves wherever the surface is scrub (about one per 0.8 m^2) as well as where a course
// places them. Each object has two levels of detail; the far one is used past kLodSwitchM.
#pragma once

#include <cstdint>

#include "core/status.h"
#include "platform/sim/course.h"
#include "platform/sim/init_array.h"
#include "platform/sim/mesh.h"
#include "platform/sim/noise.h"
#include "platform/sim/sun_shadow.h"
#include "platform/sim/terrain.h"

namespace lagr::sim {

enum class WorldObjectKind : uint8_t { kTree, kConifer, kRock, kBarrel, kBush, kFenceSpan };

constexpr float kLodSwitchM = 35.0f;

struct WorldObject {
  WorldObjectKind kind = WorldObjectKind::kTree;
  float x_m = 0, y_m = 0, z_m = 0;  // base on the ground (fence span: its first post)
  float x2_m = 0, y2_m = 0;         // fence span: the second post
  float height_m = 0;               // top above the base
  float radius_m = 0;               // crown, rock, bush or barrel radius
  float collide_radius_m = 0;       // > 0: a solid obstacle of this radius about (x, y) (trunk, rock, barrel)
  bool entangles = false;           // a bush the robot tangles in (those of scrub surfaces are the surface's)
  uint32_t seed = 0;                // shape and colour variation
  float bound[4] = {};              // bounding sphere: centre x, y, z, radius
  uint32_t first_tri[2] = {}, tri_count[2] = {};  // per level of detail
  uint32_t first_vertex[2] = {}, vertex_count[2] = {};
};

// What the footprint touched.
struct Contact {
  float x_m = 0, y_m = 0;  // the contact point, world frame
  int object = -1;         // index into objects()
};

// The robot's footprint: a rectangle about a centre, turned by yaw.
struct Footprint {
  float cx_m, cy_m, yaw_rad;
  float half_length_m, half_width_m;
};

class SimWorld {
 public:
  SimWorld() = default;
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  // Copies the course, builds terrain, objects, meshes, the shadow map.
  // @retval kOk, kOutOfMemory, kTooLarge (more objects than kMaxWorldObjects)
  Status init(const Course& course, Error* err);

  const Course& course() const { return *course_; }
  const Terrain& terrain() const { return terrain_; }
  const NoiseTile& noise() const { return *noise_; }
  const StaticMesh& mesh() const { return mesh_; }
  const WorldObject* objects() const { return objects_.data(); }
  int object_count() const { return object_count_; }
  const SunShadow& shadow() const { return shadow_; }
  // Unit vector toward the sun, world frame.
  Vec3f sun_direction() const { return sun_; }

  // First solid object (trunk, rock, barrel, fence) the footprint overlaps, if any.
  bool footprint_contact(const Footprint& fp, Contact* contact) const;
  // Whether the footprint is inside a bush that entangles (scrub surfaces are asked of the terrain).
  bool footprint_in_bush(const Footprint& fp) const;
  // Clearance (m) from a point to the nearest solid obstacle's surface (negative inside), up to
  // max_m: for placing things and checking courses.
  float obstacle_clearance_m(float x_m, float y_m, float max_m) const;

  size_t bytes() const;

 private:
  Status place_objects(Error* err);
  Status build_meshes(Error* err);
  bool add_object(const WorldObject& o);

  InitArray<Course> course_storage_;
  Course* course_ = nullptr;
  InitArray<NoiseTile> noise_storage_;
  NoiseTile* noise_ = nullptr;
  Terrain terrain_;
  InitArray<WorldObject> objects_;
  int object_count_ = 0;
  StaticMesh mesh_;
  SunShadow shadow_;
  Vec3f sun_;
};

constexpr int kMaxWorldObjects = 200000;
static_assert(kMaxWorldObjects < (1 << 24), "an object index fits MeshTriangle::object_part");

}  // namespace lagr::sim
