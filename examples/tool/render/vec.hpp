// Small 3-D vector for the renderer. World axes: x east, y up, z north; metres.
#pragma once

#include <cmath>

namespace tristereo {
namespace render {

struct vec3 {
  double x = 0, y = 0, z = 0;
  constexpr vec3() = default;
  constexpr vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  double operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};

inline vec3 operator+(vec3 a, vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline vec3 operator-(vec3 a, vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline vec3 operator-(vec3 a) {
  return {-a.x, -a.y, -a.z};
}
inline vec3 operator*(vec3 a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline vec3 operator*(double s, vec3 a) {
  return a * s;
}
inline vec3 operator/(vec3 a, double s) {
  return a * (1.0 / s);
}
inline vec3& operator+=(vec3& a, vec3 b) {
  return a = a + b;
}
inline double dot(vec3 a, vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline vec3 cross(vec3 a, vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(vec3 a) {
  return std::sqrt(dot(a, a));
}
inline vec3 normalize(vec3 a) {
  const double l = length(a);
  return l > 0 ? a / l : vec3{};
}
inline vec3 min(vec3 a, vec3 b) {
  return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)};
}
inline vec3 max(vec3 a, vec3 b) {
  return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)};
}

// Unit vector in the horizontal plane at compass angle yaw (radians, 0 = +z, pi/2 = +x).
inline vec3 heading(double yaw) {
  return {std::sin(yaw), 0.0, std::cos(yaw)};
}

inline constexpr vec3 world_up{0.0, 1.0, 0.0};
inline constexpr double pi = 3.14159265358979323846;

inline double clamp(double v, double lo, double hi) {
  return v < lo ? lo : v > hi ? hi : v;
}
inline double smoothstep(double e0, double e1, double v) {
  const double t = clamp((v - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
inline double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}

}  // namespace render
}  // namespace tristereo
