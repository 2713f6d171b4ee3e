// Cost of the mean-curvature gradient at surface points of blocky shapes: the closed forms that
// meanCurvatureGradientBody dispatches to, against the central differences they replace, timed side by
// side in interleaved rounds (median of the rounds), in ns per call. A benchmark that prints numbers,
// not a test (tests/cpp/test_shape_function.cpp pins the closed forms against the differences).
//
//   g++ -O3 -march=native -mno-avx512f -ffp-contract=off -std=c++17 -Iliggghts_src_patch/addon/kernels \
//       tests/bench/curvature_gradient_bench.cpp -o build/bench/curvature_gradient_bench
//   build/bench/curvature_gradient_bench [rounds]
#include "superquadric_midway_kernels.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace sqmidway;

namespace {

template <class F>
double nsPerCall(const std::vector<Vec3>& points, F&& f, double& sink) {
  const auto start = std::chrono::steady_clock::now();
  for (const Vec3& x : points) sink += f(x).x;
  const auto end = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(end - start).count() / points.size();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 7;
  const double shapes[][2] = {{8, 2}, {4, 2}, {6, 3}, {4, 8}, {4, 4}, {8, 8}};
  std::printf("n1,n2,closed_ns,differences_ns,closed_over_differences\n");
  double sink = 0.0;
  for (const auto& n : shapes) {
    const Shape s = makeShape(0.8, 1.0, 1.3, n[0], n[1]);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Vec3> points(20000);
    for (Vec3& x : points) x = supportPointBody(s, {u(rng), u(rng), u(rng)});
    std::vector<double> closed, differences;
    for (int r = 0; r < rounds; ++r) {
      closed.push_back(nsPerCall(points, [&](const Vec3& x) { return meanCurvatureGradientBody(s, x); }, sink));
      differences.push_back(
          nsPerCall(points, [&](const Vec3& x) { return detail::meanCurvatureGradientByDifferences(s, x); }, sink));
    }
    const double c = median(closed), d = median(differences);
    std::printf("%g,%g,%.1f,%.1f,%.3f\n", n[0], n[1], c, d, c / d);
  }
  std::fprintf(stderr, "(checksum %g)\n", sink);
  return 0;
}
