// One contact per flat patch of a triangle mesh (header-only C++17, no LIGGGHTS includes).
//
// A convex particle touching a flat patch of coplanar triangles touches one plane, whichever triangle
// lies under its deepest point. Mesh detection reports the patch once per triangle near that point (two
// on a shared edge, six on a shared vertex), so each triangle that gives a face contact claims its plane
// for the particle in this force pass (FlatPatchClaims): the first claim of a plane wins, later triangles
// of the same plane are skipped. faceHoldsPoint tells a face contact from an edge contact: whether the
// projection of the particle's deepest point onto the triangle's plane lies in it.
#ifndef SUPERQUADRIC_MIDWAY_MESH_PATCHES_H
#define SUPERQUADRIC_MIDWAY_MESH_PATCHES_H

#include "superquadric_midway_walls.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sqmidway {

// True if the projection of p onto the plane of the triangle (a, b, c) lies in the triangle, up to
// `tolerance` in barycentric weight (1e-9: 1 nm on a 1 m triangle). False for a degenerate triangle.
inline bool faceHoldsPoint(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double tolerance = 1e-9) {
  const Vec3 w = barycentricWeights(p, a, b, c);
  return w.x >= -tolerance && w.y >= -tolerance && w.z >= -tolerance;  // NaN compares false
}

// True if the triangle's area is negligible against its longest edge squared (a sliver or a repeated
// node): its plane and barycentric weights are then undefined.
inline bool isDegenerateTriangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double longest = std::max({dot(b - a, b - a), dot(c - b, c - b), dot(a - c, a - c)});
  const double twiceArea = norm(cross(b - a, c - a));
  return !(twiceArea > 1e-10 * longest);
}

// The planes each particle has been given a face contact with in the current force pass. A pass is one
// step's loop over the mesh; a new step, another particle in the slot (atoms are re-sorted) or a
// triangle claiming again for the same particle (the step is being recomputed) starts a fresh record.
// The record holds nothing from earlier steps, so a run continued from a restart file counts the same.
class FlatPatchClaims {
 public:
  // Claims the plane {X : normal . X = offset} (unit normal towards the particle) for particle `slot`
  // (its local index; `tag` its global ID) by triangle `triangle` in step `step`. False if another
  // triangle already claimed the same plane for this particle in this pass.
  bool claim(int slot, std::int64_t tag, std::int64_t step, int triangle, const Vec3& normal, double offset,
             double lengthTolerance) {
    if (slot >= static_cast<int>(records_.size())) records_.resize(static_cast<std::size_t>(slot) + 1);
    Record& r = records_[static_cast<std::size_t>(slot)];
    bool fresh = r.step != step || r.tag != tag;
    for (const Claim& c : r.claims) fresh = fresh || c.triangle == triangle;
    if (fresh) {
      r.claims.clear();
      r.step = step;
      r.tag = tag;
    }
    for (const Claim& c : r.claims)
      if (dot(c.normal, normal) > 1.0 - 1e-10 && std::fabs(c.offset - offset) <= lengthTolerance) return false;
    r.claims.push_back(Claim{triangle, normal, offset});
    return true;
  }

 private:
  struct Claim {
    int triangle;
    Vec3 normal;
    double offset;
  };
  struct Record {
    std::int64_t step = -1, tag = -1;
    std::vector<Claim> claims;
  };
  std::vector<Record> records_;
};

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_MESH_PATCHES_H
