#include "hexapod/core/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexapod {
namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

bool lexicographic_less(const Vec2& a, const Vec2& b) {
  return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

Mat3 rotation_Rp(double gamma, double beta, double phi) {
  return (Eigen::AngleAxisd(phi, Vec3::UnitZ()) * Eigen::AngleAxisd(beta, Vec3::UnitY()) *
          Eigen::AngleAxisd(gamma, Vec3::UnitX())).toRotationMatrix();
}

void robot_forward(const RobotModel& model, const JointVector& q, RobotFrames& out) {
  for (std::size_t i = 0; i < kLegs; ++i) leg_forward(model.legs[i], leg_angles(q, i), out.legs[i]);
}

Vec3 robot_cog(const RobotModel& model, const RobotFrames& frames, const Mat3& R_p) {
  Vec3 sum = Vec3::Zero();  // m_0 * [X_0 Y_0 Z_0] = 0: the body COG is the origin of {G}
  double mass = model.body_mass;
  for (std::size_t i = 0; i < kLegs; ++i) {
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
      const JointSpec& js = model.legs[i].joints[j];
      // Link j ends at frame {j+2}: frames index j+1 (Eqs. 9, 10, 11).
      const Vec3 c = frames.legs[i].frames[j + 1] * Vec3(-js.bias, 0.0, 0.0);
      sum += js.mass * c;
      mass += js.mass;
    }
  }
  return R_p * (sum / mass);
}

void support_polygon(const std::array<Vec2, kLegs>& points, const std::array<bool, kLegs>& mask, SupportPolygon& out) {
  std::array<Vec2, kLegs> p;
  std::size_t m = 0;
  for (std::size_t i = 0; i < kLegs; ++i)
    if (mask[i]) p[m++] = points[i];
  // Insertion sort: six points at most (std::sort here trips GCC 12's -Warray-bounds).
  for (std::size_t i = 1; i < m; ++i)
    for (std::size_t j = i; j > 0 && lexicographic_less(p[j], p[j - 1]); --j) std::swap(p[j], p[j - 1]);
  // Drop exact duplicates so a degenerate hull has distinct vertices.
  m = static_cast<std::size_t>(std::unique(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(m)) - p.begin());
  out.n = 0;
  if (m < 3) {
    for (std::size_t i = 0; i < m; ++i) out.vertex[out.n++] = p[i];
    return;
  }
  std::array<Vec2, 2 * kLegs> h;
  std::size_t k = 0;
  constexpr double kEps = 1e-12;
  for (std::size_t i = 0; i < m; ++i) {  // lower hull
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= kEps) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = m - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= kEps) --k;
    h[k++] = p[i];
  }
  const std::size_t n = k - 1;  // last point repeats the first
  for (std::size_t i = 0; i < n; ++i) out.vertex[i] = h[i];
  out.n = n;
}

Vec2 polygon_centroid(const SupportPolygon& poly) {
  if (poly.n == 0) return Vec2::Zero();
  double area2 = 0.0;
  Vec2 c = Vec2::Zero();
  for (std::size_t i = 0; i < poly.n; ++i) {
    const Vec2& a = poly.vertex[i];
    const Vec2& b = poly.vertex[(i + 1) % poly.n];
    const double w = a.x() * b.y() - b.x() * a.y();
    area2 += w;
    c += w * (a + b);
  }
  if (poly.n < 3 || std::abs(area2) < 1e-15) {
    Vec2 mean = Vec2::Zero();
    for (std::size_t i = 0; i < poly.n; ++i) mean += poly.vertex[i];
    return mean / static_cast<double>(poly.n);
  }
  return c / (3.0 * area2);
}

double stability_margin(const SupportPolygon& poly, const Vec2& p) {
  if (poly.n == 0) return -std::numeric_limits<double>::infinity();
  if (poly.n == 1) return -(p - poly.vertex[0]).norm();
  double nearest = std::numeric_limits<double>::infinity();
  bool inside = poly.n >= 3;
  for (std::size_t i = 0; i < poly.n; ++i) {
    const Vec2& a = poly.vertex[i];
    const Vec2& b = poly.vertex[(i + 1) % poly.n];
    nearest = std::min(nearest, segment_distance(p, a, b));
    if (cross(a, b, p) < 0.0) inside = false;
  }
  return inside ? nearest : -nearest;
}

}  // namespace hexapod
