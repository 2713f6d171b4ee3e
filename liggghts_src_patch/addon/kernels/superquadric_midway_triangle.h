// The contact of one superquadric with one mesh triangle (header-only C++17, no LIGGGHTS includes).
//
// The triangle's plane first: the particle's deepest point beyond it is a support point (closed form,
// contactWithPlane). If that point's foot on the plane lies in the triangle, the contact is the face's.
// Otherwise it is with an edge or a corner: the point of the triangle's boundary deepest inside the
// particle, that is the least normalised shape function G along each edge (a convex function of the
// edge parameter, since the particle is convex), and the plane through that point normal to the gradient
// of G there (made normal to the edge for an edge point), so that the plane holds the edge. This is
// LIGGGHTS's own rule for superquadrics (TriMesh::resolveTriSuperquadricContact), solved to round-off
// instead of iterated to a tolerance; as there, the edge or corner contact is kept only where it is
// shallower than the face's, and a contact shallower than 1e-3 of the particle's semi-axis a is the face's
// (it straddles a crease between nearly coplanar facets, as in a fine drum shell, whose edge contacts
// would tilt the normal by the particle's curvature instead of the facets' angle). An edge or corner the
// mesh marks inactive (shared with a coplanar neighbour) is no feature of the surface: the face's contact
// goes on across it.
#ifndef SUPERQUADRIC_MIDWAY_TRIANGLE_H
#define SUPERQUADRIC_MIDWAY_TRIANGLE_H

#include "superquadric_midway_mesh_patches.h"
#include "superquadric_midway_walls.h"

#include <algorithm>
#include <cmath>

namespace sqmidway {

// The point of segment p + t (q - p), t in [0, 1], where the particle's G is least, and G there.
struct SegmentPoint {
  Vec3 point;
  double t = 0.0;
  double value = 0.0;  // G at point: < 0 inside the particle
  Vec3 gradient;       // grad G at point
};

// Ellipsoids: G + 1 = sqrt(y^T M y) along y = p - centre + t d is least at the vertex of the quadratic.
// Other shapes: the root of dG/dt = grad G . d by Newton on d^T (Hess G) d, safeguarded by bisection of
// the bracket [0, 1], to a step of 1e-14 of the segment.
inline SegmentPoint deepestPointOfSegment(const Shape& shape, const Pose& pose, const Vec3& p, const Vec3& q) {
  const Vec3 d = q - p;
  SegmentPoint r;
  if (usesQuadric(shape, pose)) {
    const Vec3 Md = pose.quadric * d;
    const double curvature = dot(d, Md);
    r.t = curvature > 0.0 ? std::clamp(-dot(p - pose.centre, Md) / curvature, 0.0, 1.0) : 0.0;
  } else {
    auto slope = [&](double t, bool withHessian, double* bend) {
      const FunctionEval e = evaluateShapeFunction(shape, pose, p + t * d, withHessian);
      if (bend) *bend = dot(d, e.hessian * d);
      return dot(e.gradient, d);
    };
    double lo = 0.0, hi = 1.0;
    if (slope(0.0, false, nullptr) >= 0.0) {
      r.t = 0.0;
    } else if (slope(1.0, false, nullptr) <= 0.0) {
      r.t = 1.0;
    } else {
      double t = 0.5;
      for (int k = 0; k < 200 && hi - lo > 1e-14; ++k) {
        double bend = 0.0;
        const double s = slope(t, true, &bend);
        if (s == 0.0) break;
        (s < 0.0 ? lo : hi) = t;
        const double next = bend > 0.0 ? t - s / bend : 0.5 * (lo + hi);
        if (std::fabs(next - t) <= 1e-14) {  // converged: a step to round-off, kept inside the bracket
          t = std::clamp(next, lo, hi);
          break;
        }
        t = next > lo && next < hi ? next : 0.5 * (lo + hi);
      }
      r.t = t;
    }
  }
  r.point = p + r.t * d;
  const FunctionEval e = evaluateShapeFunction(shape, pose, r.point, false);
  r.value = e.value;
  r.gradient = e.gradient;
  return r;
}

enum class TriangleFeature { NONE, FACE, EDGE, CORNER };

// A plane contact shallower than this fraction of the semi-axis a that reaches the triangle is the face's
// (TriMesh::resolveTriSuperquadricContact's rule).
constexpr double kShallowFaceFraction = 1e-3;

struct TriangleContact {
  WallContact wall;  // status NO_CONTACT for NONE
  TriangleFeature feature = TriangleFeature::NONE;
  int index = -1;  // EDGE: k for the edge from node k to node k+1 (mod 3); CORNER: the node
};

// Which edges (k: node k to node k+1) and corners of a mesh triangle are features of the surface.
struct TriangleFeatures {
  bool edge[3] = {true, true, true};
  bool corner[3] = {true, true, true};
};

// The contact of the particle with the triangle of nodes node[0..2], whose plane normal `face` (unit)
// points to the particle's side.
inline TriangleContact contactWithTriangle(const Shape& shape, const Pose& pose, const Vec3 (&node)[3], const Vec3& face,
                                           const SolverSettings& settings, const TriangleFeatures& active = {}) {
  TriangleContact r;
  r.wall = contactWithPlane(shape, pose, node[0], face, settings);
  if (r.wall.status != ContactStatus::CONTACT) return r;  // the particle does not reach the plane
  const Vec3 foot = r.wall.particlePoint + r.wall.overlap * face;
  if (faceHoldsPoint(foot, node[0], node[1], node[2])) {
    r.feature = TriangleFeature::FACE;
    return r;
  }
  SegmentPoint deepest;
  int edge = -1;
  for (int k = 0; k < 3; ++k) {
    const SegmentPoint s = deepestPointOfSegment(shape, pose, node[k], node[(k + 1) % 3]);
    if (edge < 0 || s.value < deepest.value) {
      deepest = s;
      edge = k;
    }
  }
  if (!(deepest.value < 0.0)) {  // the particle crosses the plane beside the triangle only
    r.wall.status = ContactStatus::NO_CONTACT;
    r.wall.overlap = 0.0;
    return r;
  }
  if (r.wall.overlap < kShallowFaceFraction * shape.a) {
    r.feature = TriangleFeature::FACE;
    return r;
  }
  const Vec3 along = node[(edge + 1) % 3] - node[edge];
  const double endTolerance = 1e-12;
  const bool corner = deepest.t <= endTolerance || deepest.t >= 1.0 - endTolerance;
  Vec3 outward = deepest.gradient;
  if (!corner) outward = outward - (dot(outward, along) / dot(along, along)) * along;
  const double length = norm(outward);
  if (!(length > 0.0)) {  // the boundary passes through the centre: keep the face's contact
    r.feature = TriangleFeature::FACE;
    return r;
  }
  const int index = corner ? (deepest.t <= endTolerance ? edge : (edge + 1) % 3) : edge;
  const WallContact boundary = contactWithPlane(shape, pose, deepest.point, (-1.0 / length) * outward, settings);
  if (!(corner ? active.corner[index] : active.edge[index]) || !(boundary.overlap < r.wall.overlap)) {
    r.feature = TriangleFeature::FACE;
    return r;
  }
  r.wall = boundary;
  r.feature = corner ? TriangleFeature::CORNER : TriangleFeature::EDGE;
  r.index = index;
  return r;
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_TRIANGLE_H
