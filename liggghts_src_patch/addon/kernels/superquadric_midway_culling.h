// Time-coherent culling of separated pairs for the midway kernels (header-only C++17, no LIGGGHTS
// includes). A pair that a plane separated by a gap m stays separated until its motion since then
// could close m: the change of the centre offset c_j - c_i, plus for each particle its rotation times
// its largest extent. A SeparationCertificate records m and the poses it was issued at; while
// motionSince(...) < m the pair needs no evaluation at all. Conservative by construction:
//   - translation: n . (c_j - c_i) changes by at most |delta(c_j - c_i)| along any unit n;
//   - rotation by theta about the centre moves a body point x by 2 sin(theta/2) |x|, and for unit
//     quaternions of the same hemisphere 2 sin(theta/2) <= 2 |q - q0| (= 4 sin(theta/4)), computed
//     without cancellation; so the support function h(n) grows by at most 2 |q - q0| extent.
#ifndef SUPERQUADRIC_MIDWAY_CULLING_H
#define SUPERQUADRIC_MIDWAY_CULLING_H

#include "superquadric_midway_algebra.h"
#include "superquadric_midway_prescreen.h"
#include "superquadric_midway_shape.h"
#include "superquadric_midway_surface.h"

#include <algorithm>
#include <cmath>

namespace sqmidway {

// The largest distance of the particle's points from its centre, bounded above: max(a, b, c) for an
// ellipsoid (blockiness 2 as makeShape judges it), the corner of the box for a blocky shape.
inline double largestExtent(double a, double b, double c, double n1, double n2) {
  if (isQuadric(n1, n2)) return std::max({a, b, c});
  return std::sqrt(a * a + b * b + c * c);
}
inline double largestExtent(const Shape& shape) {
  return largestExtent(shape.a, shape.b, shape.c, shape.n1, shape.n2);
}

// A unit quaternion (w, x, y, z) as LIGGGHTS stores it, normalised.
struct UnitQuaternion {
  double q[4] = {1.0, 0.0, 0.0, 0.0};
};
inline UnitQuaternion unitQuaternion(const double* q) {
  const double squared = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  UnitQuaternion u;
  // LIGGGHTS's integrator keeps |q| = 1 to round-off; that error (below the bound's slack) needs no division
  const double scale = std::fabs(squared - 1.0) <= 1e-13 ? 1.0 : 1.0 / std::sqrt(squared);
  for (int k = 0; k < 4; ++k) u.q[k] = scale * q[k];
  return u;
}
// An upper bound of 2 sin(theta/2) for the rotation theta between two unit quaternions: 2 min |q -+ q0|.
inline double rotationChordBound(const UnitQuaternion& now, const UnitQuaternion& then) {
  double minus = 0.0, plus = 0.0;
  for (int k = 0; k < 4; ++k) {
    minus += (now.q[k] - then.q[k]) * (now.q[k] - then.q[k]);
    plus += (now.q[k] + then.q[k]) * (now.q[k] + then.q[k]);
  }
  return 2.0 * std::sqrt(std::min(minus, plus));
}

// A plane that separated the pair (i first, as the caller orders it) by `margin` at the poses below.
struct SeparationCertificate {
  double margin = 0.0;  // <= 0: no certificate
  Vec3 centreOffset;    // c_j - c_i at issue
  UnitQuaternion orientationI, orientationJ;
};
constexpr int CERTIFICATE_VALUES = 12;  // margin, offset (3), two quaternions (4 each), as stored in a history

inline void storeCertificate(const SeparationCertificate& c, double* out) {
  out[0] = c.margin;
  out[1] = c.centreOffset.x; out[2] = c.centreOffset.y; out[3] = c.centreOffset.z;
  for (int k = 0; k < 4; ++k) {
    out[4 + k] = c.orientationI.q[k];
    out[8 + k] = c.orientationJ.q[k];
  }
}
inline SeparationCertificate loadCertificate(const double* in) {
  SeparationCertificate c;
  c.margin = in[0];
  c.centreOffset = Vec3{in[1], in[2], in[3]};
  for (int k = 0; k < 4; ++k) {
    c.orientationI.q[k] = in[4 + k];
    c.orientationJ.q[k] = in[8 + k];
  }
  return c;
}

// How far the pair's motion since the certificate could have closed a gap: |delta(c_j - c_i)| + the
// rotation chords times the extents.
inline double motionSince(const SeparationCertificate& c, const Vec3& centreOffset, const UnitQuaternion& qi,
                          const UnitQuaternion& qj, double extentI, double extentJ) {
  return norm(centreOffset - c.centreOffset) + rotationChordBound(qi, c.orientationI) * extentI +
         rotationChordBound(qj, c.orientationJ) * extentJ;
}
// True while the certificate still proves the pair apart (the relative round-off slack keeps it
// conservative where the bound and the gap are computed to the last digit).
inline bool stillSeparated(const SeparationCertificate& c, const Vec3& centreOffset, const UnitQuaternion& qi,
                           const UnitQuaternion& qj, double extentI, double extentJ) {
  if (!(c.margin > 0.0)) return false;
  const double motion = motionSince(c, centreOffset, qi, qj, extentI, extentJ);
  return motion + 1e-12 * (extentI + extentJ) < c.margin;
}

// A lower bound of the gap between the particles, per unit length: the largest of the support-plane
// gaps along the centre line and along i's normal at `midway` (the warm start of a pre-screened pair, or
// the midway point a solve found apart), and of the box gap along `boxAxis` (a separating axis 0-14 of
// prescreenPair; -1 for none). 0 if none is positive.
inline double separationGap(const Shape& si, const Pose& pi, const Shape& sj, const Pose& pj, int boxAxis,
                            const MidwayPoint* midway) {
  const Vec3 d = pj.centre - pi.centre;
  double best = 0.0;
  auto along = [&](Vec3 n) {
    const double len = norm(n);
    if (!(len > 0.0) || !isFinite(n)) return;
    n = (1.0 / len) * n;
    const double hi = supportFunction(si, pi, n), hj = supportFunction(sj, pj, -n);
    best = std::max(best, dot(n, d) - hi - hj - 1e-12 * (hi + hj));
  };
  along(d);
  if (midway != nullptr && isUsable(*midway))
    along(evaluateShapeFunction(si, pi, pi.centre + midway->offsetFromCentreI, false).gradient);
  if (boxAxis >= 0 && boxAxis <= 14) best = std::max(best, boundingBoxGap(si, pi, sj, pj, boxAxis));
  return best;
}

// A certificate for a pair found apart (by prescreenPair, or by a solve), or none (margin 0) if no gap
// is positive; the arguments as for separationGap, with each particle's quaternion as LIGGGHTS stores it.
inline SeparationCertificate issueCertificate(const Shape& si, const Pose& pi, const double* quatI, const Shape& sj,
                                              const Pose& pj, const double* quatJ, int boxAxis,
                                              const MidwayPoint* midway) {
  SeparationCertificate c;
  c.margin = separationGap(si, pi, sj, pj, boxAxis, midway);
  c.centreOffset = pj.centre - pi.centre;
  c.orientationI = unitQuaternion(quatI);
  c.orientationJ = unitQuaternion(quatJ);
  return c;
}

// The certificate of a pair from its result c of solvePairContact (si, pi, sj, pj the same pair): the gaps of
// the pre-screens' verdict and of the warm start if they separated it, the gaps at the midway point a solve
// found apart; none (margin 0) for a contact, a failed solve or a solve apart without a usable midway point.
inline SeparationCertificate certificateFor(const Shape& si, const Pose& pi, const double* quatI, const Shape& sj,
                                            const Pose& pj, const double* quatJ, const PairContact& c) {
  if (c.status != ContactStatus::NO_CONTACT || !(c.prescreened || isUsable(c.midway))) return SeparationCertificate{};
  return issueCertificate(si, pi, quatI, sj, pj, quatJ, c.prescreened ? c.midway.separatingAxis : -1, &c.midway);
}

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_CULLING_H
