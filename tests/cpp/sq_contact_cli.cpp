// Kernel results for pairs given on stdin, for comparison with an independent reference.
//
// Input: CSV, one pair per line (lines starting with a letter or '#' are skipped), 24 columns:
//   a_i,b_i,c_i,n1_i,n2_i,x_i,y_i,z_i,qw_i,qx_i,qy_i,qz_i, then the same 12 for j.
// Output (stdout): CSV with a header; per pair the cold-start result, then a warm-start check: j is
// moved by 1e-3 L and turned by 0.01 rad, the moved pair solved warm (from the cold midway point) and
// cold; warm_overlap_diff is their relative overlap difference.
// Summary (stderr): mean iterations and fallback / failure counts.
#include "test_helpers.h"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace sqmidway;

namespace {

const char* statusName(ContactStatus s) {
  return s == ContactStatus::CONTACT ? "CONTACT" : (s == ContactStatus::NO_CONTACT ? "NO_CONTACT" : "FAILED");
}

void printDiagnostics(const char* label, const Diagnostics& d) {
  std::fprintf(stderr,
               "%s: cold_solves=%llu mean_cold_iterations=%.4f warm_solves=%llu mean_warm_iterations=%.4f "
               "damped_fallbacks=%llu robust_fallbacks=%llu failures=%llu\n",
               label, (unsigned long long)d.coldSolves, d.meanColdIterations(), (unsigned long long)d.warmSolves,
               d.meanWarmIterations(), (unsigned long long)d.dampedFallbacks, (unsigned long long)d.robustFallbacks,
               (unsigned long long)d.failures);
}

}  // namespace

int main() {
  const SolverSettings settings;
  Diagnostics coldDiag, warmDiag, movedColdDiag;
  const Pose nudge = sqtest::poseFromAxisAngle({0.0, 0.0, 0.0}, {1.0, 2.0, 3.0}, 0.01);
  std::printf("status,overlap,nx,ny,nz,x0,y0,z0,scale,curvature_i,curvature_j,radius_eff,iterations,"
              "warm_status,warm_iterations,warm_overlap_diff\n");
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;
    for (char& ch : line)
      if (ch == ',') ch = ' ';
    std::istringstream in(line);
    double v[24];
    for (double& x : v) in >> x;
    if (!in) {
      std::fprintf(stderr, "bad input line: %s\n", line.c_str());
      return 2;
    }
    const Shape si = makeShape(v[0], v[1], v[2], v[3], v[4]);
    const Shape sj = makeShape(v[12], v[13], v[14], v[15], v[16]);
    const Pose pi = makePose({v[5], v[6], v[7]}, v[8], v[9], v[10], v[11]);
    const Pose pj = makePose({v[17], v[18], v[19]}, v[20], v[21], v[22], v[23]);
    const PairContact r = solvePairContact(si, pi, sj, pj, nullptr, settings, coldDiag);

    const double L = 0.5 * (si.volumeEquivalentRadius + sj.volumeEquivalentRadius);
    Pose moved = pj;
    moved.centre = pj.centre + (1e-3 * L) * Vec3{0.6, -0.48, 0.64};
    moved.rotation = nudge.rotation * pj.rotation;
    const MidwayPoint* warm = r.status == ContactStatus::FAILED ? nullptr : &r.midway;
    const PairContact w = solvePairContact(si, pi, sj, moved, warm, settings, warm ? warmDiag : movedColdDiag);
    const PairContact c = solvePairContact(si, pi, sj, moved, nullptr, settings, movedColdDiag);
    const double warmDiff = (w.status == ContactStatus::CONTACT && c.status == ContactStatus::CONTACT)
                                ? std::fabs(w.overlap - c.overlap) / c.overlap
                                : 0.0;
    const Vec3 X0 = pi.centre + r.midway.offsetFromCentreI;
    std::printf("%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%s,%d,%.3e\n",
                statusName(r.status), r.overlap, r.normal.x, r.normal.y, r.normal.z, X0.x, X0.y, X0.z,
                r.scaleAtMidway, r.curvatureI, r.curvatureJ, r.effectiveRadius, r.iterations, statusName(w.status),
                w.iterations, warmDiff);
  }
  printDiagnostics("cold", coldDiag);
  printDiagnostics("warm", warmDiag);
  printDiagnostics("moved_cold", movedColdDiag);
  return 0;
}
