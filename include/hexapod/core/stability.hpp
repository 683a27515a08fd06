// Statically stable walking on an incline (Section 3.2, Figs. 13-14):
//   R_p            Eq. 7, rotation {0} -> {G} from the IMU angles gamma (X), beta (Y), phi (Z)
//   cog            Eqs. 9-12, robot COG in {G}; its vertical projection is (X_COG, Y_COG)
//   support polygon  convex hull of the supporting feet projected on the X_G Y_G plane
//   ideal COG      centroid of the support polygon (Fig. 13)
//   S_m            stability margin, Fig. 14: shortest distance from the projected COG to the
//                  polygon's edges; negative when the projection lies outside
// Everything here is allocation-free and works on fixed-size arrays.
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"

namespace hexapod {

using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;

// Eq. 7: R_p = Rz(phi) Ry(beta) Rx(gamma).
Mat3 rotation_Rp(double gamma, double beta, double phi);

// Frames of all legs for one configuration (the per-tick workspace of forward kinematics).
struct RobotFrames {
  std::array<LegFrames, kLegs> legs;
};
void robot_forward(const RobotModel& model, const JointVector& q, RobotFrames& out);

// Eqs. 9-12 in {G}: link COGs at -bias_1 on x of {2}, -bias_2 on x of {3}, -bias_3 on x of {4}
// (the paper prints +bias_3 on z of {4}, which for its twists lies off the tibia; see docs/method.md),
// body COG at the origin of {G}.
Vec3 robot_cog(const RobotModel& model, const RobotFrames& frames, const Mat3& R_p);

struct SupportPolygon {
  std::array<Vec2, kLegs> vertex{};  // counter-clockwise, no repeated or collinear points
  std::size_t n = 0;
};

// Convex hull (Andrew's monotone chain) of the points whose mask bit is set.
void support_polygon(const std::array<Vec2, kLegs>& points, const std::array<bool, kLegs>& mask, SupportPolygon& out);
// Area centroid (the ideal COG); for fewer than 3 vertices the mean of the vertices.
Vec2 polygon_centroid(const SupportPolygon& poly);
// S_m, metres. Inside: distance to the nearest edge (> 0). Outside or on a degenerate polygon
// (fewer than 3 vertices): minus the distance to the polygon. Empty polygon: -infinity.
double stability_margin(const SupportPolygon& poly, const Vec2& p);

}  // namespace hexapod
