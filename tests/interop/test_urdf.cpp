// The generated URDF, read back with urdfdom (an independent parser): its joints are exactly the
// robot description's, with its limits, and composing its joint origins and rotations from
// base_link to each <leg>_foot reproduces hexapod::foot_position turned into REP-103's base_link,
// and so does robot_tree(), the list /tf is published from.
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/urdf/tree.hpp"
#include "hexapod/urdf/urdf.hpp"

namespace hexapod::interop {
namespace {

Iso3 to_iso(const urdf::Pose& p) {
  Iso3 T = Iso3::Identity();
  T.translate(Vec3(p.position.x, p.position.y, p.position.z));
  T.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
  return T;
}

// base_link -> link, walking parent joints up from link; q by joint name.
Iso3 chain(const urdf::ModelInterface& m, const std::string& link, const RobotModel& robot, const JointVector& q) {
  Iso3 T = Iso3::Identity();
  for (urdf::LinkConstSharedPtr l = m.getLink(link); l->parent_joint; l = m.getLink(l->parent_joint->parent_link_name)) {
    const auto& j = *l->parent_joint;
    Iso3 step = to_iso(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE) {
      const int k = robot.joint_index(j.name);
      EXPECT_GE(k, 0) << j.name;
      step.rotate(Eigen::AngleAxisd(q[static_cast<std::size_t>(k)], Vec3(j.axis.x, j.axis.y, j.axis.z)));
    }
    T = step * T;
  }
  return T;
}

class Urdf : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = urdf::parseURDF(make_urdf(robot_, "hexapod"));
    ASSERT_TRUE(model_) << "urdfdom rejected the generated URDF";
  }
  RobotModel robot_ = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  urdf::ModelInterfaceSharedPtr model_;
};

TEST_F(Urdf, RevoluteJointsAreTheRobotDescriptionsWithItsLimits) {
  std::vector<std::string> revolute;
  for (const auto& [name, j] : model_->joints_)
    if (j->type == urdf::Joint::REVOLUTE) revolute.push_back(name);
  auto expected = robot_.joint_names();
  std::sort(expected.begin(), expected.end());  // joints_ is a std::map: sorted by name
  EXPECT_EQ(revolute, expected);
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& js = robot_.joint(k);
    const auto j = model_->getJoint(js.name);
    ASSERT_TRUE(j && j->limits) << js.name;
    EXPECT_DOUBLE_EQ(j->limits->lower, js.lower);
    EXPECT_DOUBLE_EQ(j->limits->upper, js.upper);
    EXPECT_DOUBLE_EQ(j->limits->effort, js.max_torque);
    EXPECT_DOUBLE_EQ(j->limits->velocity, js.max_velocity);
  }
  EXPECT_EQ(model_->getRoot()->name, "base_link");
}

TEST_F(Urdf, JointChainReproducesFootPosition) {
  std::mt19937 rng(7);
  std::vector<JointVector> configs(1);
  configs[0].fill(0.0);
  JointVector standing{};
  ASSERT_EQ(standing_pose(robot_, standing), IkStatus::kOk);
  configs.push_back(standing);
  for (int n = 0; n < 20; ++n) {
    JointVector q{};
    for (std::size_t k = 0; k < kJoints; ++k)
      q[k] = std::uniform_real_distribution<double>(robot_.joint(k).lower, robot_.joint(k).upper)(rng);
    configs.push_back(q);
  }
  for (const auto& q : configs) {
    for (std::size_t leg = 0; leg < kLegs; ++leg) {
      const Vec3 want = base_from_frame0() * foot_position(robot_.legs[leg], leg_angles(q, leg));
      const Vec3 got = chain(*model_, robot_.legs[leg].name + "_foot", robot_, q).translation();
      EXPECT_LT((got - want).norm(), 1e-9) << robot_.legs[leg].name << " got " << got.transpose() << " want "
                                           << want.transpose();
    }
  }
}

// What /tf publishes (robot_tree, joint_pose) composes to the same feet as the URDF's chain.
TEST_F(Urdf, RobotTreeComposesToTheURDFsFeet) {
  std::mt19937 rng(11);
  const auto tree = robot_tree(robot_);
  for (int n = 0; n < 10; ++n) {
    JointVector q{};
    for (std::size_t k = 0; k < kJoints; ++k)
      q[k] = std::uniform_real_distribution<double>(robot_.joint(k).lower, robot_.joint(k).upper)(rng);
    std::map<std::string, Iso3> in_base{{"base_link", Iso3::Identity()}};
    for (const TreeJoint& j : tree) {
      ASSERT_TRUE(in_base.count(j.parent)) << j.name << ": parent " << j.parent << " not before it";
      in_base[j.child] = in_base[j.parent] * joint_pose(j, j.joint >= 0 ? q[static_cast<std::size_t>(j.joint)] : 0.0);
    }
    for (const auto& leg : robot_.legs) {
      const Vec3 urdf_foot = chain(*model_, leg.name + "_foot", robot_, q).translation();
      EXPECT_LT((in_base.at(leg.name + "_foot").translation() - urdf_foot).norm(), 1e-12) << leg.name;
    }
  }
  EXPECT_EQ(tree.size(), model_->joints_.size());
}

// REP-103: X forward, Y left. The front legs (FL1, FR1) are ahead, the FL legs on the left; imu_link
// keeps frame {0}'s axes, whose Y is forward.
TEST_F(Urdf, BaseLinkIsXForwardYLeftAndImuLinkHasFrame0Axes) {
  JointVector q{};
  ASSERT_EQ(standing_pose(robot_, q), IkStatus::kOk);
  for (const char* front : {"FL1", "FR1"}) EXPECT_GT(chain(*model_, std::string(front) + "_foot", robot_, q).translation().x(), 0.05);
  for (const char* left : {"FL1", "FL2", "FL3"}) EXPECT_GT(chain(*model_, std::string(left) + "_foot", robot_, q).translation().y(), 0.05);
  for (const char* right : {"FR1", "FR2", "FR3"}) EXPECT_LT(chain(*model_, std::string(right) + "_foot", robot_, q).translation().y(), -0.05);
  ASSERT_TRUE(model_->getLink("imu_link"));
  const Iso3 imu = chain(*model_, "imu_link", robot_, q);
  EXPECT_LT((imu.rotation() * Vec3::UnitY() - Vec3::UnitX()).norm(), 1e-12);   // imu Y = forward
  EXPECT_LT((imu.rotation() * Vec3::UnitX() + Vec3::UnitY()).norm(), 1e-12);   // imu X = right
}

TEST_F(Urdf, EveryLegEndsInAFootLinkUnderBaseLink) {
  for (const auto& leg : robot_.legs) {
    const auto foot = model_->getLink(leg.name + "_foot");
    ASSERT_TRUE(foot) << leg.name;
    int revolute = 0;
    for (auto l = foot; l->parent_joint; l = model_->getLink(l->parent_joint->parent_link_name))
      revolute += l->parent_joint->type == urdf::Joint::REVOLUTE ? 1 : 0;
    EXPECT_EQ(revolute, 3) << leg.name;
  }
}

}  // namespace
}  // namespace hexapod::interop
