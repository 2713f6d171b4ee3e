// Small dense algebra for the superquadric midway kernels (header-only C++17, no LIGGGHTS includes):
// 3-vectors, 3x3 matrices, and LU factors of the 3x3 and 4x4 systems of the solver and its gradient.
#ifndef SUPERQUADRIC_MIDWAY_ALGEBRA_H
#define SUPERQUADRIC_MIDWAY_ALGEBRA_H

#include <algorithm>
#include <cmath>

// Small vector operations are forced inline: in the large translation unit that instantiates LIGGGHTS's
// contact models, GCC otherwise calls them out of line (measured: 7 % of a drum's loop in norm and operator*).
#if defined(__GNUC__)
#define SQMIDWAY_INLINE inline __attribute__((always_inline))
#else
#define SQMIDWAY_INLINE inline
#endif

namespace sqmidway {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
  SQMIDWAY_INLINE double operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
  SQMIDWAY_INLINE double& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
};
SQMIDWAY_INLINE Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
SQMIDWAY_INLINE Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
SQMIDWAY_INLINE Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
SQMIDWAY_INLINE Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
SQMIDWAY_INLINE double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
SQMIDWAY_INLINE Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
SQMIDWAY_INLINE double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
SQMIDWAY_INLINE bool isFinite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

struct Mat3 {
  double m[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
};
SQMIDWAY_INLINE Vec3 operator*(const Mat3& A, const Vec3& v) {
  Vec3 r;
  for (int k = 0; k < 3; ++k) r[k] = A.m[k][0] * v.x + A.m[k][1] * v.y + A.m[k][2] * v.z;
  return r;
}
SQMIDWAY_INLINE Vec3 transposeTimes(const Mat3& A, const Vec3& v) {
  Vec3 r;
  for (int k = 0; k < 3; ++k) r[k] = A.m[0][k] * v.x + A.m[1][k] * v.y + A.m[2][k] * v.z;
  return r;
}
SQMIDWAY_INLINE double trace(const Mat3& A) { return A.m[0][0] + A.m[1][1] + A.m[2][2]; }
SQMIDWAY_INLINE Mat3 operator*(const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) C.m[i][j] += A.m[i][k] * B.m[k][j];
  return C;
}
SQMIDWAY_INLINE Mat3 transpose(const Mat3& A) {
  Mat3 T;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T.m[i][j] = A.m[j][i];
  return T;
}
// R S R^T: a body-frame tensor seen in the world frame.
SQMIDWAY_INLINE Mat3 rotateTensor(const Mat3& R, const Mat3& S) { return R * S * transpose(R); }
// A symmetric S written as R diag(d) R^T: a body-frame diagonal tensor seen in the world frame.
SQMIDWAY_INLINE Mat3 rotateDiagonal(const Mat3& R, const Vec3& d) {
  Mat3 S;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      S.m[i][j] = S.m[j][i] = R.m[i][0] * d.x * R.m[j][0] + R.m[i][1] * d.y * R.m[j][1] + R.m[i][2] * d.z * R.m[j][2];
  return S;
}
// v^T S v for a symmetric S.
SQMIDWAY_INLINE double quadraticForm(const Mat3& S, const Vec3& v) { return dot(v, S * v); }

// Solves S x = b for a symmetric 3x3 S by its adjugate; false if S is singular to round-off relative
// to its largest entry.
inline bool solveSymmetric3(const Mat3& S, const Vec3 b[], Vec3 x[], int count) {
  const double(&m)[3][3] = S.m;
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[1][2], c01 = m[0][2] * m[1][2] - m[0][1] * m[2][2];
  const double c02 = m[0][1] * m[1][2] - m[0][2] * m[1][1], c11 = m[0][0] * m[2][2] - m[0][2] * m[0][2];
  const double c12 = m[0][1] * m[0][2] - m[0][0] * m[1][2], c22 = m[0][0] * m[1][1] - m[0][1] * m[0][1];
  const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  double scale = 0.0;
  for (const auto& row : m)
    for (double v : row) scale = std::max(scale, std::fabs(v));
  if (!(std::fabs(det) > 1e-12 * scale * scale * scale)) return false;
  const double inv = 1.0 / det;
  for (int k = 0; k < count; ++k) {
    const Vec3& v = b[k];
    x[k] = {inv * (c00 * v.x + c01 * v.y + c02 * v.z), inv * (c01 * v.x + c11 * v.y + c12 * v.z),
            inv * (c02 * v.x + c12 * v.y + c22 * v.z)};
  }
  return true;
}

namespace detail {

// LU factors of an N x N matrix (N <= 4) with partial pivoting: one factorisation, any number of
// right-hand sides, and transposed solves (the adjoint of potentialGradient).
template <int N>
struct LuFactors {
  double lu[N][N];
  int row[N];  // row k of the factors is row row[k] of A

  // False if A is singular to round-off relative to its largest entry.
  bool factor(const double A[N][N]) {
    double scale = 0.0;
    for (int i = 0; i < N; ++i) {
      row[i] = i;
      for (int j = 0; j < N; ++j) scale = std::max(scale, std::fabs(lu[i][j] = A[i][j]));
    }
    if (!(scale > 0.0) || !std::isfinite(scale)) return false;
    for (int col = 0; col < N; ++col) {
      int pivot = col;
      for (int r = col + 1; r < N; ++r)
        if (std::fabs(lu[r][col]) > std::fabs(lu[pivot][col])) pivot = r;
      if (!(std::fabs(lu[pivot][col]) > 1e-14 * scale)) return false;
      if (pivot != col) {
        for (int j = 0; j < N; ++j) std::swap(lu[col][j], lu[pivot][j]);
        std::swap(row[col], row[pivot]);
      }
      for (int r = col + 1; r < N; ++r) {
        const double f = lu[r][col] /= lu[col][col];
        for (int j = col + 1; j < N; ++j) lu[r][j] -= f * lu[col][j];
      }
    }
    return true;
  }

  // factor(A); if A is singular, factor(A shifted by shiftDiagonal(block, shift)).
  bool factorShifted(const double A[N][N], int block, double shift);

  // b <- A^-1 b.
  void solve(double b[N]) const {
    double y[N];
    for (int r = 0; r < N; ++r) {
      y[r] = b[row[r]];
      for (int c = 0; c < r; ++c) y[r] -= lu[r][c] * y[c];
    }
    for (int r = N - 1; r >= 0; --r) {
      for (int c = r + 1; c < N; ++c) y[r] -= lu[r][c] * y[c];
      y[r] /= lu[r][r];
    }
    std::copy(y, y + N, b);
  }

  // b <- A^-T b: with P A = L U, A^T = U^T L^T P, so U^T z = b, L^T y = z, then undo the row order.
  void solveTransposed(double b[N]) const {
    double z[N];
    for (int r = 0; r < N; ++r) {
      z[r] = b[r];
      for (int c = 0; c < r; ++c) z[r] -= lu[c][r] * z[c];
      z[r] /= lu[r][r];
    }
    for (int r = N - 1; r >= 0; --r)
      for (int c = r + 1; c < N; ++c) z[r] -= lu[c][r] * z[c];
    for (int r = 0; r < N; ++r) b[row[r]] = z[r];
  }
};

// Solves A x = b in place (b <- x); false if A is singular (see LuFactors::factor).
template <int N>
bool solveLinear(const double A[N][N], double b[N]) {
  LuFactors<N> f;
  if (!f.factor(A)) return false;
  f.solve(b);
  return true;
}

// Adds `shift` times the largest |entry| of A to its first `block` diagonal entries: a
// Levenberg-Marquardt-like shift that keeps a solve finite where flat faces leave the Hessians
// without tangential curvature.
template <int N>
void shiftDiagonal(double A[N][N], int block, double shift) {
  double scale = 0.0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) scale = std::max(scale, std::fabs(A[i][j]));
  for (int k = 0; k < block; ++k) A[k][k] += shift * scale;
}

template <int N>
bool LuFactors<N>::factorShifted(const double A[N][N], int block, double shift) {
  if (factor(A)) return true;
  double shifted[N][N];
  std::copy(&A[0][0], &A[0][0] + N * N, &shifted[0][0]);
  shiftDiagonal<N>(shifted, block, shift);
  return factor(shifted);
}

// solveLinear, with the shift of LuFactors::factorShifted if A is singular.
template <int N>
bool solveLinearShifted(const double A[N][N], double b[N], int block, double shift) {
  LuFactors<N> f;
  if (!f.factorShifted(A, block, shift)) return false;
  f.solve(b);
  return true;
}

}  // namespace detail

}  // namespace sqmidway

#endif  // SUPERQUADRIC_MIDWAY_ALGEBRA_H
