// Small 3-vectors and rotations over any scalar: double evaluates, Expr derives.
// Written once (Eigen/CppAD style) so every derivation has a numeric twin.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include <bipedgen/model/axis.h>

namespace bipedgen::biped {

template <typename T>
struct Vec3 {
  T x{}, y{}, z{};

  friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(const T& s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
  Vec3& operator+=(const Vec3& b) {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
};

template <typename T>
Vec3<T> Cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <typename T>
T Dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// Row-major 3x3 rotation; columns are the rotated frame's axes.
template <typename T>
struct Rot3 {
  std::array<std::array<T, 3>, 3> m{};

  static Rot3 Identity() {
    Rot3 r;
    r.m[0][0] = T(1.0);
    r.m[1][1] = T(1.0);
    r.m[2][2] = T(1.0);
    r.m[0][1] = r.m[0][2] = r.m[1][0] = r.m[1][2] = r.m[2][0] = r.m[2][1] = T(0.0);
    return r;
  }

  Vec3<T> operator*(const Vec3<T>& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
};

// r^T v: v in the axes of the frame r is turned to.
template <typename T>
Vec3<T> TransposeTimes(const Rot3<T>& r, const Vec3<T>& v) {
  return {r.m[0][0] * v.x + r.m[1][0] * v.y + r.m[2][0] * v.z,
          r.m[0][1] * v.x + r.m[1][1] * v.y + r.m[2][1] * v.z,
          r.m[0][2] * v.x + r.m[1][2] * v.y + r.m[2][2] * v.z};
}

// A constant 3x3 (an inertia tensor), row-major; zero entries add no term.
using Matrix3 = std::array<std::array<double, 3>, 3>;

inline bool IsZero(const Matrix3& a) {
  for (const auto& row : a)
    for (double v : row)
      if (v != 0.0) return false;
  return true;
}

template <typename T>
Vec3<T> Times(const Matrix3& a, const Vec3<T>& v) {
  const std::array<const T*, 3> in = {&v.x, &v.y, &v.z};
  std::array<T, 3> out{};
  for (int i = 0; i < 3; ++i) {
    bool any = false;
    for (int j = 0; j < 3; ++j) {
      if (a[i][j] == 0.0) continue;
      const T term = T(a[i][j]) * *in[j];
      out[i] = any ? out[i] + term : term;
      any = true;
    }
    if (!any) out[i] = T(0.0);
  }
  return {out[0], out[1], out[2]};
}

// The axis's direction in the frame r is turned to: r's column for it.
template <typename T>
Vec3<T> Column(const Rot3<T>& r, model::Axis axis) {
  const int c = axis == model::Axis::kX ? 0 : axis == model::Axis::kY ? 1 : 2;
  return {r.m[0][c], r.m[1][c], r.m[2][c]};
}

// R * Rot_axis(angle), touching only the two columns the rotation mixes, so a
// symbolic chain stays as small as the hand-written eq. (2).
template <typename T>
Rot3<T> RotateAbout(const Rot3<T>& r, model::Axis axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  // Columns (a, b) rotate as a' = c a + s b, b' = -s a + c b for the pairs
  // x: (y, z), y: (z, x), z: (x, y) — right-handed elementary rotations.
  int a = 1, b = 2;
  if (axis == model::Axis::kY) a = 2, b = 0;
  if (axis == model::Axis::kZ) a = 0, b = 1;
  Rot3<T> out = r;
  for (int i = 0; i < 3; ++i) {
    out.m[i][a] = c * r.m[i][a] + s * r.m[i][b];
    out.m[i][b] = c * r.m[i][b] - s * r.m[i][a];
  }
  return out;
}

// A joint's unit axis in its parent's frame (every frame is parallel to the
// body's at the zero pose, so this is the URDF axis in the body's axes).
// Exactly +x, +y or +z keeps the elementary form above, so the paper's
// kernels stay as small as eq. (2); any other axis (tilted, signed) turns by
// Rodrigues' formula with the axis's numbers as constants.
struct JointAxis {
  std::optional<model::Axis> elementary;
  std::array<double, 3> u{0.0, 0.0, 1.0};

  static JointAxis Of(const std::array<double, 3>& v) {
    JointAxis a;
    a.u = v;
    for (int c = 0; c < 3; ++c)
      if (v[c] == 1.0 && v[(c + 1) % 3] == 0.0 && v[(c + 2) % 3] == 0.0)
        a.elementary = c == 0 ? model::Axis::kX : c == 1 ? model::Axis::kY : model::Axis::kZ;
    return a;
  }
};

// The axis in the frame r is turned to: r u.
template <typename T>
Vec3<T> Column(const Rot3<T>& r, const JointAxis& axis) {
  if (axis.elementary) return Column(r, *axis.elementary);
  Vec3<T> out{T(0.0), T(0.0), T(0.0)};
  const auto& u = axis.u;
  for (int c = 0; c < 3; ++c) {
    if (u[c] == 0.0) continue;
    out.x = out.x + T(u[c]) * r.m[0][c];
    out.y = out.y + T(u[c]) * r.m[1][c];
    out.z = out.z + T(u[c]) * r.m[2][c];
  }
  return out;
}

// R * Rot(u, angle) with Rot = u u^T + c (I - u u^T) + s [u]x; each entry's
// three coefficients are numbers, and zero ones add no term.
template <typename T>
Rot3<T> RotateAbout(const Rot3<T>& r, const JointAxis& axis, const T& angle) {
  if (axis.elementary) return RotateAbout(r, *axis.elementary, angle);
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  const auto& u = axis.u;
  const double k[3][3] = {{0.0, -u[2], u[1]}, {u[2], 0.0, -u[0]}, {-u[1], u[0], 0.0}};
  Rot3<T> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T sum{};
      bool any = false;
      for (int l = 0; l < 3; ++l) {
        const double a = u[l] * u[j], b = (l == j ? 1.0 : 0.0) - u[l] * u[j], d = k[l][j];
        if (a == 0.0 && b == 0.0 && d == 0.0) continue;
        T m{};
        bool has = false;
        const auto add = [&](const T& term) {
          m = has ? m + term : term;
          has = true;
        };
        if (a != 0.0) add(T(a));
        if (b != 0.0) add(T(b) * c);
        if (d != 0.0) add(T(d) * s);
        const T term = r.m[i][l] * m;
        sum = any ? sum + term : term;
        any = true;
      }
      out.m[i][j] = any ? sum : T(0.0);
    }
  return out;
}

}  // namespace bipedgen::biped
