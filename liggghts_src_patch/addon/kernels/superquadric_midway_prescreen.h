// The cheap pre-screens of a pair solve for the midway kernels (header-only C++17, no LIGGGHTS includes):
// separating planes from the support functions of ellipsoids and from the bounding boxes of any shape.
// A pair they reject cannot touch and is not solved.
#ifndef SUPERQUADRIC_MIDWAY_PRESCREEN_H
#define SUPERQUADRIC_MIDWAY_PRESCREEN_H

#include "superquadric_midway_contact.h"
#include "superquadric_midway_surface.h"

#include <cmath>

namespace sqmidway {

namespace detail {
// The boxes |x| <= a, |y| <= b, |z| <= c that contain the particles, j's in i's frame, for the 15 axes of
// the separating-axis test (Gottschalk et al. 1996). Axes 0-2: i's faces, 3-5: j's faces, 6 + 3k + l:
// the edge cross products of i's axis k and j's axis l.
struct BoxPair {
  double A[3], B[3];
  Mat3 R;  // j's axes in i's frame
  Vec3 t;  // c_j - c_i in i's frame
  double absR[3][3];
  double slack;
  BoxPair(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj)
      : A{si.a, si.b, si.c}, B{sj.a, sj.b, sj.c}, R(transpose(pi.rotation) * pj.rotation),
        t(transposeTimes(pi.rotation, pj.centre - pi.centre)),
        slack(1e-12 * (si.a + si.b + si.c + sj.a + sj.b + sj.c)) {
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) absR[k][l] = std::fabs(R.m[k][l]) + 1e-12;  // parallel edges: no zero axis
  }
  // Along `axis`: the centre offset's projection and the two boxes' reach (both in units of the
  // axis's length), and that length.
  struct Projection {
    double offset, reach, length;
  };
  Projection along(int axis) const {
    if (axis < 3) return {t[axis], A[axis] + B[0] * absR[axis][0] + B[1] * absR[axis][1] + B[2] * absR[axis][2], 1.0};
    if (axis < 6) {
      const int k = axis - 3;
      return {t[0] * R.m[0][k] + t[1] * R.m[1][k] + t[2] * R.m[2][k],
              B[k] + A[0] * absR[0][k] + A[1] * absR[1][k] + A[2] * absR[2][k], 1.0};
    }
    const int k = (axis - 6) / 3, l = (axis - 6) % 3;
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3, l1 = (l + 1) % 3, l2 = (l + 2) % 3;
    const double ra = A[k1] * absR[k2][l] + A[k2] * absR[k1][l];
    const double rb = B[l1] * absR[k][l2] + B[l2] * absR[k][l1];
    return {t[k2] * R.m[k1][l] - t[k1] * R.m[k2][l], ra + rb,
            std::sqrt(R.m[k1][l] * R.m[k1][l] + R.m[k2][l] * R.m[k2][l])};
  }
  bool separates(int axis) const {
    const Projection p = along(axis);
    return std::fabs(p.offset) > p.reach + slack;
  }
};
}  // namespace detail

// Separating-axis test of the particles' bounding boxes: the index (0-14) of an axis that separates
// them, or -1 if none does, i.e. if the particles may touch. Axis `firstAxis` (the last step's
// separating axis) is tested first.
inline int boundingBoxSeparatingAxis(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, int firstAxis = -1) {
  const detail::BoxPair boxes(si, pi, sj, pj);
  if (firstAxis >= 0 && firstAxis < 15 && boxes.separates(firstAxis)) return firstAxis;
  for (int axis = 0; axis < 15; ++axis)
    if (axis != firstAxis && boxes.separates(axis)) return axis;
  return -1;
}
// The gap between the two boxes along box axis `axis` (0-14), per unit length, less a bound of its
// round-off; <= 0 if the axis does not separate them or is too short to divide by.
inline double boundingBoxGap(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, int axis) {
  const detail::BoxPair boxes(si, pi, sj, pj);
  const detail::BoxPair::Projection p = boxes.along(axis);
  if (!(p.length > 1e-6)) return 0.0;
  const double roundOff = boxes.slack + 1e-12 * (std::fabs(boxes.t.x) + std::fabs(boxes.t.y) + std::fabs(boxes.t.z));
  return (std::fabs(p.offset) - p.reach - boxes.slack - roundOff) / p.length;
}
// False only if the particles certainly do not touch.
inline bool boundingBoxesOverlap(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj) {
  return boundingBoxSeparatingAxis(si, pi, sj, pj) < 0;
}

// True if a plane normal to n (pointing from i towards j, any length: the test is homogeneous in n)
// separates the particles: h_i(n) + h_j(-n) < n . (c_j - c_i), with a round-off margin so that touching
// pairs are never rejected.
inline bool separatedAlong(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, const Vec3& n) {
  const double hi = supportFunction(si, pi, n), hj = supportFunction(sj, pj, -n);
  return hi + hj + 1e-12 * (hi + hj) < dot(n, pj.centre - pi.centre);
}

// The pre-screens of solvePairContact. Unless the pair touched at the warm start: for two ellipsoids
// (cheap support functions) the plane of the warm start's normal, then the plane normal to the centre
// line; then for every shape the bounding boxes, the last separating axis first. Returns -2 if the pair
// may touch (solve it), -1 if a support plane separates it, else the separating box axis (0-14).
inline int prescreenPair(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, const MidwayPoint* warmStart) {
  const bool warm = warmStart != nullptr && isUsable(*warmStart);
  if (warm && warmStart->touching) return -2;
  if (si.path != ShapePath::GENERAL && sj.path != ShapePath::GENERAL) {
    if (warm) {
      const Vec3 g = evaluateShapeFunction(si, pi, pi.centre + warmStart->offsetFromCentreI, false).gradient;
      if (isFinite(g) && norm(g) > 0.0 && separatedAlong(si, pi, sj, pj, g)) return -1;
    }
    const Vec3 d = pj.centre - pi.centre;
    if (norm(d) > 0.0 && separatedAlong(si, pi, sj, pj, d)) return -1;
  }
  const int axis = boundingBoxSeparatingAxis(si, pi, sj, pj, warmStart ? warmStart->separatingAxis : -1);
  return axis >= 0 ? axis : -2;
}

// The result of a pair that prescreenPair separated (verdict >= -1): NO_CONTACT, the warm start's
// midway point kept (without extrapolation) for the next step.
inline PairContact prescreenedContact(const MidwayPoint* warmStart, int verdict) {
  PairContact r;
  r.status = ContactStatus::NO_CONTACT;
  if (warmStart != nullptr && isUsable(*warmStart)) r.midway = *warmStart;
  else r.midway.mu = 0.0;  // no warm start: the pair may be far apart
  r.midway.offsetChange = Vec3{};
  r.midway.muChange = 0.0;
  r.midway.touching = false;
  r.midway.separatingAxis = verdict;
  r.prescreened = true;
  return r;
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_PRESCREEN_H
