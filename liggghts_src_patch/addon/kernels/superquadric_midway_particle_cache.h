// Per-particle data of the superquadric midway add-on, indexed like LIGGGHTS's atom arrays (local and
// ghost atoms): the Shape with its evaluation path, the Pose (with an ellipsoid's world quadric), and the solver counts of the current
// step. Header-only C++17, no LIGGGHTS includes; atom_style superquadric/midway owns one, and
// surface superquadric/midway keeps its own when the stock atom style is used.
//
// Entries are validated, not invalidated: a Shape is rebuilt when (a, b, c, n1, n2) differ from the
// ones it was built from, a Pose when the centre or the quaternion differs. So the cache stays correct
// whatever moves, sorts or migrates atoms, and a particle seen by several contacts in a step builds
// its rotation matrix once.
#ifndef SUPERQUADRIC_MIDWAY_PARTICLE_CACHE_H
#define SUPERQUADRIC_MIDWAY_PARTICLE_CACHE_H

#include "superquadric_midway_shape.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace sqmidway {

// Contact solves of one particle during one step (pair and wall contacts it took part in).
struct SolverCounts {
  double solves = 0.0;            // narrow-phase solves (including pre-screened and closed-form ones)
  double newtonIterations = 0.0;  // summed over its solves
  double maxIterations = 0.0;     // of its worst solve
  double fallbacks = 0.0;         // line-searched restarts and bisections
  double failures = 0.0;          // FAILED solves (no force)
  double wallSolves = 0.0;        // of the solves, those against walls
  double wallFailures = 0.0;      // of the failures, those against walls
};

class ParticleCache {
 public:
  void reserve(int n) {
    if (n > static_cast<int>(entries_.size())) entries_.resize(static_cast<std::size_t>(n));
  }
  // Atom j takes over atom i's slot (LIGGGHTS AtomVec::copy).
  void copy(int i, int j) {
    reserve(std::max(i, j) + 1);
    entries_[j] = entries_[i];
  }
  std::size_t memoryBytes() const { return entries_.capacity() * sizeof(Entry); }

  // Shape of particle k; `error` receives validateShape's message (and the shape is not cached) if
  // the parameters are unusable.
  const Shape& shape(int k, const double axes[3], const double blockiness[2], std::string& error) {
    reserve(k + 1);
    Entry& e = entries_[k];
    const double key[5] = {axes[0], axes[1], axes[2], blockiness[0], blockiness[1]};
    if (!e.shapeValid || !equal(e.shapeKey, key, 5)) {
      error = validateShape(key[0], key[1], key[2], key[3], key[4]);
      e.shapeValid = error.empty();
      if (!e.shapeValid) return e.shape;
      std::copy(key, key + 5, e.shapeKey);
      e.shape = makeShape(key[0], key[1], key[2], key[3], key[4]);
      e.poseValid = false;  // its quadric belongs to the old shape
    }
    return e.shape;
  }

  // Pose of particle k at centre x and quaternion q (w, x, y, z), with the world-frame quadric of an
  // ellipsoid attached (withQuadric); `shape` is what shape(k, ...) returned this step.
  const Pose& pose(int k, const double x[3], const double q[4], const Shape& shape) {
    reserve(k + 1);
    Entry& e = entries_[k];
    const double key[7] = {x[0], x[1], x[2], q[0], q[1], q[2], q[3]};
    if (!e.poseValid || !equal(e.poseKey, key, 7)) {
      std::copy(key, key + 7, e.poseKey);
      e.pose = withQuadric(shape, makePose(Vec3{x[0], x[1], x[2]}, q[0], q[1], q[2], q[3]));
      e.poseValid = true;
    }
    return e.pose;
  }

  // A pass: a stretch of calls (LIGGGHTS's pair loop) in which no particle moves. The first use of a
  // particle in a pass checks and builds its entry (shape(), pose(), then markPrepared); later uses in
  // the same pass read it unchecked (preparedShape, preparedPose). So a pass prepares only the particles
  // it touches, each once.
  void beginPass() { ++pass_; }
  bool isPrepared(int k) const {
    return k < static_cast<int>(entries_.size()) && entries_[static_cast<std::size_t>(k)].pass == pass_;
  }
  void markPrepared(int k) { entries_[static_cast<std::size_t>(k)].pass = pass_; }
  const Shape& preparedShape(int k) const { return entries_[static_cast<std::size_t>(k)].shape; }
  const Pose& preparedPose(int k) const { return entries_[static_cast<std::size_t>(k)].pose; }

  // Adds one solve of particle k in step `step`; the counts restart with each new step.
  void record(int k, std::int64_t step, int iterations, int fallbacks, bool failed) {
    SolverCounts& c = countsOf(k, step);
    c.solves += 1.0;
    c.newtonIterations += iterations;
    c.maxIterations = std::max(c.maxIterations, static_cast<double>(iterations));
    c.fallbacks += fallbacks;
    c.failures += failed ? 1.0 : 0.0;
  }
  // Adds one wall contact solve of particle k (closed form or sampled, no Newton iterations).
  void recordWall(int k, std::int64_t step, int fallbacks, bool failed) {
    record(k, step, 0, fallbacks, failed);
    SolverCounts& c = countsOf(k, step);
    c.wallSolves += 1.0;
    c.wallFailures += failed ? 1.0 : 0.0;
  }
  // Counts of particle k in step `step` (zero if it had no contact solve then).
  SolverCounts counts(int k, std::int64_t step) const {
    if (k >= static_cast<int>(entries_.size()) || entries_[k].countsStep != step) return SolverCounts{};
    return entries_[k].counts;
  }

 private:
  // Particle k's counts of step `step`, restarted at a new step.
  SolverCounts& countsOf(int k, std::int64_t step) {
    reserve(k + 1);
    Entry& e = entries_[k];
    if (e.countsStep != step) {
      e.counts = SolverCounts{};
      e.countsStep = step;
    }
    return e.counts;
  }
  struct Entry {
    double shapeKey[5] = {0, 0, 0, 0, 0};
    double poseKey[7] = {0, 0, 0, 0, 0, 0, 0};
    bool shapeValid = false, poseValid = false;
    Shape shape;
    Pose pose;
    std::int64_t countsStep = -1;
    SolverCounts counts;
    std::uint64_t pass = 0;  // the pass in which shape and pose were last prepared (0: none)
  };
  static bool equal(const double* a, const double* b, int n) {
    for (int k = 0; k < n; ++k)
      if (a[k] != b[k]) return false;
    return true;
  }
  std::vector<Entry> entries_;
  std::uint64_t pass_ = 0;
};

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_PARTICLE_CACHE_H
