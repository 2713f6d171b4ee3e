// The types of a pair contact solve for the midway kernels (header-only C++17, no LIGGGHTS includes): the
// solver settings and counters, the warm start a wrapper stores per pair, and the result of a solve.
#ifndef SUPERQUADRIC_MIDWAY_CONTACT_H
#define SUPERQUADRIC_MIDWAY_CONTACT_H

#include "superquadric_midway_algebra.h"
#include "superquadric_midway_shape.h"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

namespace sqmidway {

// The one place of the solver's defaults (the surface model's keyword defaults are these).
struct SolverSettings {
  double residualTolerance = 1e-10;   // on |grad G_i + mu^2 grad G_j| / |grad G_i| and on |G_i - G_j|
  double roundingFloorResidual = 1e-9;  // accepted when Newton's step has shrunk to round-off
  double flatPatchResidual = 1e-7;      // accepted where the Jacobian is singular (parallel flat faces)
  int maxNewtonIterations = 25;
  int maxDampedIterations = 80;
  int maxBisectionSteps = 64;
  int maxPolishIterations = 8;  // plain Newton after the bisection
  int coldStartRefinements = 1;  // support-point updates of the cold start's common normal (0: centre line)
  double curvatureCapFactor = 10.0;   // local radius R <= curvatureCapFactor * volume-equivalent radius
};

inline std::string validateCurvatureCapFactor(double factor) {
  std::ostringstream msg;
  if (!(factor > 0.0 && std::isfinite(factor))) msg << "curvature cap factor must be finite and > 0 (got " << factor << ")";
  return msg.str();
}

// Counters accumulated over calls; a wrapper keeps one per rank and reports it.
struct Diagnostics {
  std::uint64_t coldSolves = 0, warmSolves = 0;
  std::uint64_t coldIterations = 0, warmIterations = 0;  // Newton iterations of every stage
  std::uint64_t dampedFallbacks = 0;  // plain Newton failed, line-searched Newton from the cold start
  std::uint64_t robustFallbacks = 0;  // that failed too, bisection on the weight of the two gauges
  std::uint64_t wallFallbacks = 0;    // cylinder: the sampled maximum needed refinement
  std::uint64_t failures = 0;         // FAILED results (no force)
  std::uint64_t closedFormSolves = 0; // sphere-sphere pairs, no iteration
  std::uint64_t prescreened = 0;      // rejected by a support-function or bounding-box test, no iteration
  std::uint64_t culled = 0;           // skipped: a separation certificate proved the pair still apart
  std::uint64_t failedTouching = 0;   // FAILED solves of touching pairs: no force this step, history kept
  std::uint64_t wallSolves = 0;       // wall contacts solved (planes, cylinders, mesh faces and edges)
  std::uint64_t wallFailures = 0;     // FAILED wall contacts (no force)
  std::uint64_t meshDuplicates = 0;   // mesh triangles skipped: their flat patch's contact was counted already
  std::uint64_t degenerateTriangles = 0;  // contacts with sliver or zero-area mesh triangles (skipped)
  double meanColdIterations() const { return coldSolves ? double(coldIterations) / double(coldSolves) : 0.0; }
  double meanWarmIterations() const { return warmSolves ? double(warmIterations) / double(warmSolves) : 0.0; }
};

enum class ContactStatus : std::uint8_t { NO_CONTACT, CONTACT, FAILED };

// What a wrapper stores per pair for the next step. The offset is relative to centre i, so it survives
// periodic images and translation of the pair.
struct MidwayPoint {
  Vec3 offsetFromCentreI;
  double mu = 1.0;           // <= 0: no midway point (isUsable is false)
  Vec3 offsetChange;         // how offset and mu changed over the last solved step: the next warm start
  double muChange = 0.0;     // is extrapolated by them (a smooth motion then needs about one Newton step)
  bool touching = false;     // the pair was in contact: the next solve skips the pre-screens
  int separatingAxis = -1;   // a bounding-box axis (0-14) that separated the pair, tested first next time
};

// A warm start the next step can use (NO_CONTACT results carry one too, pre-screened ones only if they had one).
inline bool isUsable(const MidwayPoint& p) {
  return isFinite(p.offsetFromCentreI) && std::isfinite(p.mu) && p.mu > 0.0;
}

struct PairContact {
  ContactStatus status = ContactStatus::FAILED;  // FAILED: nothing below is meaningful, apply no force
  MidwayPoint midway;            // also set for NO_CONTACT
  double scaleAtMidway = 0.0;    // t = H_i(X0) = H_j(X0) (not set by the pre-screens)
  Vec3 normal;                   // unit, out of i towards j (LIGGGHTS sidata.en is -normal)
  Vec3 surfacePointI, surfacePointJ, contactPoint;
  double overlap = 0.0;          // |surfacePointI - surfacePointJ|
  double curvatureI = 0.0, curvatureJ = 0.0;  // mean curvature of i at surfacePointI, of j at surfacePointJ
  double radiusI = 0.0, radiusJ = 0.0, effectiveRadius = 0.0;  // capped local radii, R* = RiRj/(Ri+Rj)
  // The converged state that potentialGradient differentiates (CONTACT only): both shape functions with
  // their Hessians at the midway point, and their gradients at the two surface points.
  FunctionEval midwayShapeI, midwayShapeJ;
  Vec3 surfaceGradientI, surfaceGradientJ;
  int iterations = 0;
  int fallbacks = 0;             // fallback stages this solve needed (line-searched restart, bisection)
  // NO_CONTACT from the pre-screens, without a solve: midway is the warm start's (or mu = 0 without one)
  // and midway.separatingAxis their verdict (-1: a support plane, 0-14: a box axis)
  bool prescreened = false;
};

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_CONTACT_H
