// Contact-level benchmark: the add-on midway kernels (liggghts_src_patch/addon) against stock LIGGGHTS's
// superquadric contact solver (calc_contact_point and friends), on the same reproducible pairs.
//
//   contact_bench pareto    [--pairs N] [--reps R] [--seed S] OUTDIR   error-vs-cost sweep (issue B item 1)
//   contact_bench stability [--repeats K] [--seed S] OUTDIR            stability map grid (issue B item 3)
//
// Writes OUTDIR/pairs.csv (the evaluated configuration of every pair, in the 24-column format of
// tests/bench/superquadric_reference.py, plus its parameters) and OUTDIR/results.csv (one row per pair,
// method, start and setting). The Python drivers (contact_pareto.py, stability_map.py) add the reference.
//
// Pairs: two identical superquadrics a = b, c = sigma a (equal volume for every sigma), n1 = n2 = n,
// random orientations. Identical shapes make stock's midway point (F_i = F_j with raw F) and the add-on's
// (equal gauges) the same point, so both solve the same problem. The centre distance along a random
// direction is bisected until the add-on's overlap is the target fraction of the smallest semi-axis; the
// reference then measures the overlap actually reached, so this construction biases no error.
//
// Starts. "cold": a new contact (add-on: centre-line point; stock: its continuation from spheres,
// calc_contact_point_if_no_previous_point_avaialable). "warm": a persistent contact after one DEM step:
// particle j was turned by rotation_jump (rad) about a random axis and moved by translation_jump L since
// the previous step; the previous step's result, solved with the same setting, is the warm start (add-on:
// its midway point; stock: calc_contact_point_using_prev_step from its previous contact point, with the
// step's velocities and dt = 1, and its previous line-search distances).
//
// Timing: every row's ns_per_call is the median over R repetitions; in each repetition all methods run on
// a pair back to back, in an order that rotates between pairs and repetitions, so load on the machine
// hits both alike. A call includes what the LIGGGHTS surface model does per pair and step: the pose
// (stock: Superquadric::set), the solve, the surface points and both mean curvatures.
#include "superquadric_midway_kernels.h"
#include "stock_solver_knobs.h"

#include "math_extra_liggghts_superquadric.h"
#include "superquadric.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace sqbench {
double stockMeritTolerance = 1e-10;
double stockStagnationTolerance = 1e-3;
int stockIterationCap = 100000;
long stockNewtonIterations = 0;
long stockLineSearches = 0;
}  // namespace sqbench

namespace {

namespace sq = sqmidway;

// ---------------------------------------------------------------- pairs
struct Particle {
  double shape[3];
  double blockiness[2];
  double centre[3];
  double quat[4];  // w, x, y, z (body -> world), as atom->quaternion
};

struct Pair {
  int id = 0;
  double sigma = 1.0, n = 2.0, overlapTarget = 0.0, rotationJump = 0.0, translationJump = 0.0;
  Particle i{}, j{};     // the configuration every method solves
  Particle jPrevious{};  // j one DEM step earlier (i does not move)
  double vj[3] = {0, 0, 0}, omegaj[3] = {0, 0, 0};  // j's velocities over that step (dt = 1)
};

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
double logUniform(Rng& rng, double lo, double hi) { return std::exp(uniform(rng, std::log(lo), std::log(hi))); }

sq::Vec3 randomUnitVector(Rng& rng) {
  std::normal_distribution<double> normal;
  const sq::Vec3 v{normal(rng), normal(rng), normal(rng)};
  return (1.0 / sq::norm(v)) * v;
}

void randomUnitQuaternion(Rng& rng, double q[4]) {
  std::normal_distribution<double> normal;
  double len = 0.0;
  for (int k = 0; k < 4; ++k) {
    q[k] = normal(rng);
    len += q[k] * q[k];
  }
  for (int k = 0; k < 4; ++k) q[k] /= std::sqrt(len);
}

// r = p * q (Hamilton product): the rotation q followed by p.
void quaternionProduct(const double p[4], const double q[4], double r[4]) {
  r[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
  r[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];
  r[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
  r[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
}

Particle makeParticle(double sigma, double n, const double quat[4]) {
  const double a = std::cbrt(1.0 / sigma);  // a b c = 1 for every sigma
  Particle p{{a, a, sigma * a}, {n, n}, {0.0, 0.0, 0.0}, {quat[0], quat[1], quat[2], quat[3]}};
  return p;
}

sq::Shape addonShape(const Particle& p) {
  return sq::makeShape(p.shape[0], p.shape[1], p.shape[2], p.blockiness[0], p.blockiness[1]);
}
sq::Pose addonPose(const Particle& p) {
  return sq::makePose({p.centre[0], p.centre[1], p.centre[2]}, p.quat[0], p.quat[1], p.quat[2], p.quat[3]);
}
double smallestSemiAxis(const Particle& p) { return std::min({p.shape[0], p.shape[1], p.shape[2]}); }
double lengthScale(const sq::Shape& si, const sq::Shape& sj) {
  return 0.5 * (si.volumeEquivalentRadius + sj.volumeEquivalentRadius);
}

// Puts j's centre at distance d from i's along `direction`, d bisected until the add-on overlap is
// `overlap`. A FAILED solve counts as too deep (it happens only near coincident centres).
void placeAtOverlap(const Particle& pi, Particle& pj, const sq::Vec3& direction, double overlap) {
  const sq::Shape si = addonShape(pi), sj = addonShape(pj);
  const sq::Pose posei = addonPose(pi);
  auto overlapAt = [&](double d) {
    for (int k = 0; k < 3; ++k) pj.centre[k] = pi.centre[k] + d * direction[k];
    sq::Diagnostics diag;
    const sq::PairContact r = sq::solvePairContact(si, posei, sj, addonPose(pj), nullptr, sq::SolverSettings{}, diag);
    if (r.status == sq::ContactStatus::FAILED) return HUGE_VAL;
    return r.status == sq::ContactStatus::CONTACT ? r.overlap : 0.0;
  };
  auto boundingRadius = [](const Particle& p) { return std::hypot(p.shape[0], p.shape[1], p.shape[2]); };
  double deep = 0.0, apart = boundingRadius(pi) + boundingRadius(pj);
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (deep + apart);
    (overlapAt(mid) > overlap ? deep : apart) = mid;
  }
  overlapAt(0.5 * (deep + apart));
}

// The pair in its evaluated configuration, and j one step earlier: turned back by rotationJump about a
// random axis, moved back by translationJump L along a random direction.
Pair makePair(Rng& rng, int id, double sigma, double n, double overlapFraction, double rotationJump,
              double translationJump) {
  Pair p;
  p.id = id;
  p.sigma = sigma;
  p.n = n;
  p.overlapTarget = overlapFraction;
  p.rotationJump = rotationJump;
  p.translationJump = translationJump;
  double qi[4], qj[4];
  randomUnitQuaternion(rng, qi);
  randomUnitQuaternion(rng, qj);
  p.i = makeParticle(sigma, n, qi);
  p.j = makeParticle(sigma, n, qj);
  placeAtOverlap(p.i, p.j, randomUnitVector(rng), overlapFraction * smallestSemiAxis(p.i));

  const sq::Vec3 axis = randomUnitVector(rng), shift = randomUnitVector(rng);
  const double L = lengthScale(addonShape(p.i), addonShape(p.j));
  const double stepBack[4] = {std::cos(0.5 * rotationJump), -std::sin(0.5 * rotationJump) * axis.x,
                              -std::sin(0.5 * rotationJump) * axis.y, -std::sin(0.5 * rotationJump) * axis.z};
  p.jPrevious = p.j;
  quaternionProduct(stepBack, p.j.quat, p.jPrevious.quat);
  for (int k = 0; k < 3; ++k) {
    p.vj[k] = translationJump * L * shift[k];
    p.omegaj[k] = rotationJump * axis[k];
    p.jPrevious.centre[k] = p.j.centre[k] - p.vj[k];
  }
  return p;
}

// Issue B item 1: sigma 0.25-4 (log-uniform), n 2-8 (a fifth exactly 2: ellipsoids), overlaps 0.01-10 %
// of the smallest semi-axis (log-uniform), one DEM step of 0.01 rad and 1e-3 L before the warm start.
// wholeBlockiness: the blocky pairs get whole n of 3-8 (as decks use) instead of any n in 2-8.
std::vector<Pair> paretoPairs(int count, unsigned long seed, bool wholeBlockiness) {
  Rng rng(seed);
  std::vector<Pair> pairs;
  for (int id = 0; id < count; ++id) {
    const double sigma = logUniform(rng, 0.25, 4.0);
    const double blocky = wholeBlockiness ? std::floor(uniform(rng, 3.0, 9.0)) : uniform(rng, 2.0, 8.0);
    const double n = uniform(rng, 0.0, 1.0) < 0.2 ? 2.0 : blocky;
    const double overlap = logUniform(rng, 1e-4, 0.1);
    pairs.push_back(makePair(rng, id, sigma, n, overlap, 0.01, 1e-3));
  }
  return pairs;
}

// Issue B item 3: every combination of the grid, `repeats` random orientations each. The translation
// per step grows with the rotation (0.1 L per rad), as both grow with dt.
std::vector<Pair> stabilityPairs(int repeats, unsigned long seed) {
  const double sigmas[] = {0.1, 0.2, 0.33, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0};
  const double blockiness[] = {2, 3, 4, 5, 6, 7, 8, 9, 10};
  const double overlaps[] = {0.0001, 0.001, 0.01, 0.05, 0.1, 0.2};
  const double rotations[] = {0.001, 0.01, 0.1, 0.3, 1.0};
  Rng rng(seed);
  std::vector<Pair> pairs;
  for (double sigma : sigmas)
    for (double n : blockiness)
      for (double overlap : overlaps)
        for (double rotation : rotations)
          for (int k = 0; k < repeats; ++k)
            pairs.push_back(makePair(rng, static_cast<int>(pairs.size()), sigma, n, overlap, rotation, 0.1 * rotation));
  return pairs;
}

// ---------------------------------------------------------------- methods
enum class Method { ADDON, STOCK };

struct Setting {
  Method method;
  double tolerance;    // add-on: residualTolerance; stock: tol1 on its merit
  int iterationCap;    // add-on: maxNewtonIterations (first stage); stock: Niter (per calc_contact_point call)
  double stagnation;   // stock only: the relative-change exit (NaN for the add-on)
  bool isDefault;
};

sq::SolverSettings addonSettings(const Setting& s) {
  sq::SolverSettings settings;
  settings.residualTolerance = s.tolerance;
  settings.maxNewtonIterations = s.iterationCap;
  return settings;
}

void applyStockKnobs(const Setting& s) {
  sqbench::stockMeritTolerance = s.tolerance;
  sqbench::stockIterationCap = s.iterationCap;
  sqbench::stockStagnationTolerance = s.stagnation;
}

const sq::SolverSettings kKernelDefaults;
const Setting kAddonDefault{Method::ADDON, kKernelDefaults.residualTolerance, kKernelDefaults.maxNewtonIterations, NAN, true};
const Setting kStockDefault{Method::STOCK, 1e-10, 100000, 1e-3, true};

std::vector<Setting> paretoSettings() {
  std::vector<Setting> settings;
  for (double tol : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10})
    settings.push_back({Method::ADDON, tol, kAddonDefault.iterationCap, NAN, false});
  settings.push_back(kAddonDefault);
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-12, 1e-14}) settings.push_back({Method::STOCK, tol, 100000, 1e-3, false});
  settings.push_back(kStockDefault);
  for (int cap : {1, 2, 4}) settings.push_back({Method::STOCK, 1e-10, cap, 1e-3, false});
  // Without the relative-change exit stock runs to its merit tolerance; capped so a stalled solve ends.
  settings.push_back({Method::STOCK, 1e-14, 200, 1e-12, false});
  return settings;
}

// What one call returns, and what the next step's warm start needs.
struct Outcome {
  int status = 2;            // 0 no contact, 1 contact, 2 failed (add-on FAILED; stock never reports it)
  bool failFlag = false;     // add-on: FAILED; stock: calc_contact_point's fail flag (NaN step or cap)
  bool fallback = false;     // add-on: line-searched or bisection stage; stock: a golden-section line search
  int iterations = 0;
  double overlap = NAN, normal[3] = {NAN, NAN, NAN}, contactPoint[3] = {NAN, NAN, NAN};
  double curvatureSink = 0.0;  // keeps the curvature work from being optimised away
  sq::MidwayPoint midway;      // add-on warm start
  double stockPoint[3] = {0, 0, 0}, stockAlpha[2] = {0, 0};  // stock warm start: contact point, line distances
};

Outcome runAddon(const sq::Shape& si, const sq::Shape& sj, const Particle& pi, const Particle& pj,
                 const sq::SolverSettings& settings, const Outcome* previous) {
  Outcome o;
  sq::Diagnostics diag;
  const sq::PairContact r =
      sq::solvePairContact(si, addonPose(pi), sj, addonPose(pj), previous ? &previous->midway : nullptr, settings, diag);
  o.status = r.status == sq::ContactStatus::CONTACT ? 1 : (r.status == sq::ContactStatus::NO_CONTACT ? 0 : 2);
  o.failFlag = r.status == sq::ContactStatus::FAILED;
  o.fallback = diag.dampedFallbacks + diag.robustFallbacks > 0;
  o.iterations = r.iterations;
  o.midway = r.midway;
  if (o.status == 1) {
    o.overlap = r.overlap;
    for (int k = 0; k < 3; ++k) {
      o.normal[k] = r.normal[k];
      o.contactPoint[k] = r.contactPoint[k];
    }
    o.curvatureSink = r.effectiveRadius;
  }
  return o;
}

// Stock's surface model (surface_model_superquadric.h, checkSurfaceIntersect with meanCurvature) for one pair.
Outcome runStock(const Particle& pi, const Particle& pj, const Pair& pair, const Outcome* previous) {
  Particle a = pi, b = pj;  // the continuation edits shape and blockiness in place (and restores them)
  Superquadric si, sj;
  si.set(a.centre, a.quat, a.shape, a.blockiness);
  sj.set(b.centre, b.quat, b.shape, b.blockiness);
  sqbench::stockNewtonIterations = 0;
  sqbench::stockLineSearches = 0;
  double still[3] = {0.0, 0.0, 0.0}, vj[3], omegaj[3];
  std::copy(pair.vj, pair.vj + 3, vj);
  std::copy(pair.omegaj, pair.omegaj + 3, omegaj);
  LIGGGHTS::ContactModels::SurfacesIntersectData sidata;
  sidata.v_i = sidata.omega_i = still;
  sidata.v_j = vj;
  sidata.omega_j = omegaj;
  sidata.mi = sidata.mj = 1.0;  // identical particles

  Outcome o;
  double point[3], fi = NAN, fj = NAN;
  if (previous) {
    const double ri = std::cbrt(a.shape[0] * a.shape[1] * a.shape[2]);
    const double rj = std::cbrt(b.shape[0] * b.shape[1] * b.shape[2]);
    double prev[3];
    std::copy(previous->stockPoint, previous->stockPoint + 3, prev);
    o.failFlag = MathExtraLiggghtsNonspherical::calc_contact_point_using_prev_step(sidata, &si, &sj, ri / (ri + rj), 1.0,
                                                                                    prev, point, fi, fj, nullptr);
    std::copy(previous->stockAlpha, previous->stockAlpha + 2, o.stockAlpha);
  } else {
    o.failFlag = MathExtraLiggghtsNonspherical::calc_contact_point_if_no_previous_point_avaialable(sidata, &si, &sj, point,
                                                                                                   fi, fj, nullptr);
  }
  o.iterations = static_cast<int>(sqbench::stockNewtonIterations);
  o.fallback = sqbench::stockLineSearches > 0;
  std::copy(point, point + 3, o.stockPoint);
  o.status = std::max(fi, fj) < 0.0 ? 1 : 0;  // NaN: no contact, as stock decides
  if (o.status == 1) {
    double en[3], pointI[3], pointJ[3], delta[3];
    for (int k = 0; k < 3; ++k) en[k] = sj.gradient[k] - si.gradient[k];
    const double len = std::sqrt(en[0] * en[0] + en[1] * en[1] + en[2] * en[2]);
    for (double& e : en) e /= len;
    o.overlap = MathExtraLiggghtsNonspherical::extended_overlap_algorithm(&si, &sj, en, &o.stockAlpha[0], &o.stockAlpha[1],
                                                                           point, pointI, pointJ, delta);
    o.curvatureSink = si.calc_curvature_coefficient(0, pointI) + sj.calc_curvature_coefficient(0, pointJ);
    for (int k = 0; k < 3; ++k) {
      o.normal[k] = -en[k];  // stock's en points from j to i
      o.contactPoint[k] = 0.5 * (pointI[k] + pointJ[k]);
    }
  }
  return o;
}

// ---------------------------------------------------------------- runs
struct Task {
  std::size_t setting;
  bool warm;
};

struct Row {
  Outcome outcome;
  std::vector<double> ns;
};

Outcome runTask(const Setting& s, const sq::Shape& si, const sq::Shape& sj, const Pair& pair, const Particle& j,
                const Outcome* previous) {
  if (s.method == Method::ADDON) return runAddon(si, sj, pair.i, j, addonSettings(s), previous);
  applyStockKnobs(s);
  return runStock(pair.i, j, pair, previous);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void writePairs(const std::string& path, const std::vector<Pair>& pairs) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) { std::perror(path.c_str()); std::exit(2); }
  std::fprintf(f, "pair_id,sigma,n,overlap_target,rotation_jump,translation_jump");
  for (const char* who : {"i", "j"})
    for (const char* col : {"a", "b", "c", "n1", "n2", "x", "y", "z", "qw", "qx", "qy", "qz"}) std::fprintf(f, ",%s_%s", col, who);
  std::fprintf(f, "\n");
  for (const Pair& p : pairs) {
    std::fprintf(f, "%d,%.17g,%.17g,%.17g,%.17g,%.17g", p.id, p.sigma, p.n, p.overlapTarget, p.rotationJump,
                 p.translationJump);
    for (const Particle* q : {&p.i, &p.j}) {
      for (double v : q->shape) std::fprintf(f, ",%.17g", v);
      for (double v : q->blockiness) std::fprintf(f, ",%.17g", v);
      for (double v : q->centre) std::fprintf(f, ",%.17g", v);
      for (double v : q->quat) std::fprintf(f, ",%.17g", v);
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

void run(const std::vector<Pair>& pairs, const std::vector<Setting>& settings, int reps, const std::string& outdir) {
  std::vector<Task> tasks;
  for (std::size_t s = 0; s < settings.size(); ++s)
    for (bool warm : {false, true}) tasks.push_back({s, warm});

  std::vector<std::vector<Row>> rows(pairs.size(), std::vector<Row>(tasks.size()));
  std::vector<std::vector<Outcome>> previous(pairs.size());  // per pair and setting: the step before
  std::vector<sq::Shape> shapesI, shapesJ;                    // built once per particle, as a wrapper would
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    shapesI.push_back(addonShape(pairs[p].i));
    shapesJ.push_back(addonShape(pairs[p].j));
    for (const Setting& s : settings)
      previous[p].push_back(runTask(s, shapesI[p], shapesJ[p], pairs[p], pairs[p].jPrevious, nullptr));
  }
  using Clock = std::chrono::steady_clock;
  double sink = 0.0;
  for (int rep = 0; rep < reps; ++rep) {
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        const std::size_t t = (k + p + static_cast<std::size_t>(rep)) % tasks.size();  // rotate the order
        const Task& task = tasks[t];
        const Outcome* warmStart = task.warm ? &previous[p][task.setting] : nullptr;
        const auto start = Clock::now();
        const Outcome o = runTask(settings[task.setting], shapesI[p], shapesJ[p], pairs[p], pairs[p].j, warmStart);
        const auto stop = Clock::now();
        sink += o.curvatureSink;
        rows[p][t].ns.push_back(std::chrono::duration<double, std::nano>(stop - start).count());
        if (rep == 0) rows[p][t].outcome = o;
      }
    }
    std::fprintf(stderr, "repetition %d/%d done\n", rep + 1, reps);
  }

  writePairs(outdir + "/pairs.csv", pairs);
  const std::string path = outdir + "/results.csv";
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) { std::perror(path.c_str()); std::exit(2); }
  std::fprintf(f, "pair_id,sigma,n,overlap_target,rotation_jump,method,start,setting,default_setting,tolerance,"
                  "iteration_cap,stagnation,iterations,ns_per_call,status,fail_flag,fallback,nan,overlap,nx,ny,nz,"
                  "cpx,cpy,cpz\n");
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Pair& pair = pairs[p];
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const Setting& s = settings[tasks[t].setting];
      const Outcome& o = rows[p][t].outcome;
      const bool nan = o.status == 1 && !(std::isfinite(o.overlap) && std::isfinite(o.normal[0]) &&
                                          std::isfinite(o.normal[1]) && std::isfinite(o.normal[2]) &&
                                          std::isfinite(o.contactPoint[0]) && std::isfinite(o.contactPoint[1]) &&
                                          std::isfinite(o.contactPoint[2]));
      char label[96];
      if (s.method == Method::ADDON)
        std::snprintf(label, sizeof label, "tol=%.0e", s.tolerance);
      else
        std::snprintf(label, sizeof label, "tol=%.0e cap=%d stag=%.0e", s.tolerance, s.iterationCap, s.stagnation);
      std::fprintf(f, "%d,%.6g,%.6g,%.6g,%.6g,%s,%s,%s,%d,%.3g,%d,%.3g,%d,%.1f,%s,%d,%d,%d,%.17g,%.17g,%.17g,%.17g,"
                      "%.17g,%.17g,%.17g\n",
                   pair.id, pair.sigma, pair.n, pair.overlapTarget, pair.rotationJump,
                   s.method == Method::ADDON ? "addon" : "stock", tasks[t].warm ? "warm" : "cold", label,
                   s.isDefault ? 1 : 0, s.tolerance, s.iterationCap, s.stagnation, o.iterations, median(rows[p][t].ns),
                   o.status == 1 ? "CONTACT" : (o.status == 0 ? "NO_CONTACT" : "FAILED"), o.failFlag ? 1 : 0,
                   o.fallback ? 1 : 0, nan ? 1 : 0, o.overlap, o.normal[0], o.normal[1], o.normal[2], o.contactPoint[0],
                   o.contactPoint[1], o.contactPoint[2]);
    }
  }
  std::fclose(f);
  std::fprintf(stderr, "wrote %s/pairs.csv and %s (%zu pairs x %zu runs; checksum %.3g)\n", outdir.c_str(), path.c_str(),
               pairs.size(), tasks.size(), sink);
}

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: contact_bench pareto [--pairs N] [--reps R] [--seed S] [--whole-blockiness] OUTDIR\n"
               "       contact_bench stability [--repeats K] [--seed S] OUTDIR\n");
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) usage();
  const std::string mode = argv[1];
  int pairCount = 2000, reps = 0, repeats = 1;  // reps 0: the mode's default
  unsigned long seed = 20261214;
  std::string outdir;
  bool wholeBlockiness = false;
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    auto value = [&] { if (k + 1 >= argc) usage(); return std::atol(argv[++k]); };
    if (arg == "--pairs") pairCount = static_cast<int>(value());
    else if (arg == "--reps") reps = static_cast<int>(value());
    else if (arg == "--repeats") repeats = static_cast<int>(value());
    else if (arg == "--seed") seed = static_cast<unsigned long>(value());
    else if (arg == "--whole-blockiness") wholeBlockiness = true;
    else if (arg.rfind("--", 0) == 0 || !outdir.empty()) usage();
    else outdir = arg;
  }
  if (outdir.empty() || reps < 0) usage();
  if (mode == "pareto")
    run(paretoPairs(pairCount, seed, wholeBlockiness), paretoSettings(), reps ? reps : 5, outdir);
  else if (mode == "stability")
    run(stabilityPairs(repeats, seed), {kAddonDefault, kStockDefault}, reps ? reps : 1, outdir);  // timing is not its point
  else
    usage();
  return 0;
}
