// The generated model: it loads, its geometry is the D-H chain, its masses are Eqs. 9-11, its
// limits are the robot description's; MuJoCo errors are exceptions, not process exits.
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "hexapod/sim/errors.hpp"
#include "hexapod/sim/mjcf.hpp"
#include "hexapod/sim/world.hpp"
#include "hexapod/core/stability.hpp"
#include "sim_test_util.hpp"

namespace hexapod::sim::test {
namespace {

// Body pose of the free joint: identity at the origin, so the world is frame {0}.
void body_at_origin(SimWorld& w) {
  mjData* d = w.data();
  const int adr = w.model()->jnt_qposadr[0];
  for (int i = 0; i < 7; ++i) d->qpos[adr + i] = 0.0;
  d->qpos[adr + 3] = 1.0;
}

TEST(SimMjcf, GeneratedModelLoadsWithOneActuatorPerJoint) {
  SimWorld w(generate_mjcf(robot(), WorldSpec{}), robot());
  EXPECT_EQ(w.model()->nu, static_cast<int>(kJoints));
  EXPECT_EQ(w.model()->njnt, static_cast<int>(kJoints) + 1);  // + the free joint
  EXPECT_EQ(w.model()->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_DOUBLE_EQ(w.model()->opt.impratio, 10.0);
}

TEST(SimMjcf, FootSitesAgreeWithForwardKinematicsOnRandomAngles) {
  SimWorld w(generate_mjcf(robot(), WorldSpec{}), robot());
  std::mt19937 rng(42);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q{};
    for (std::size_t k = 0; k < kJoints; ++k) {
      const JointSpec& j = robot().joint(k);
      q[k] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    body_at_origin(w);
    w.set_joint_positions(q);
    for (std::size_t i = 0; i < kLegs; ++i) {
      const Vec3 expected = foot_position(robot().legs[i], leg_angles(q, i));
      const Eigen::Map<const Eigen::Vector3d> sim(w.data()->site_xpos + 3 * w.foot_site(i));
      worst = std::max(worst, (sim - expected).norm());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(SimMjcf, MassesAndCogFollowEquations9To12) {
  SimWorld w(generate_mjcf(robot(), WorldSpec{}), robot());
  const mjModel* m = w.model();
  EXPECT_NEAR(m->body_subtreemass[w.torso_body()], robot().total_mass(), 1e-12);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q{};
    for (std::size_t k = 0; k < kJoints; ++k) {
      const JointSpec& j = robot().joint(k);
      q[k] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    body_at_origin(w);
    w.set_joint_positions(q);
    mj_comPos(w.model(), w.data());  // subtree COMs
    RobotFrames frames;
    robot_forward(robot(), q, frames);
    const Vec3 cog = robot_cog(robot(), frames, Mat3::Identity());
    const Eigen::Map<const Eigen::Vector3d> sim(w.data()->subtree_com + 3 * w.torso_body());
    EXPECT_LT((sim - cog).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(SimMjcf, JointAndTorqueLimitsComeFromTheDescription) {
  SimWorld w(generate_mjcf(robot(), WorldSpec{}), robot());
  const mjModel* m = w.model();
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot().joint(k);
    const int jid = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
    ASSERT_GE(jid, 0) << j.name;
    EXPECT_TRUE(m->jnt_limited[jid]) << j.name;
    EXPECT_NEAR(m->jnt_range[2 * jid], j.lower, 1e-12);
    EXPECT_NEAR(m->jnt_range[2 * jid + 1], j.upper, 1e-12);
    const int a = w.actuator(k);
    EXPECT_TRUE(m->actuator_forcelimited[a]);
    EXPECT_NEAR(m->actuator_forcerange[2 * a + 1], j.max_torque, 1e-12);
    EXPECT_NEAR(m->actuator_forcerange[2 * a], -j.max_torque, 1e-12);
    EXPECT_NEAR(m->dof_damping[w.dof_adr(k)], j.max_torque / j.max_velocity, 1e-12);
  }
  // The paper's servos: RX-64 on the femur (5.3 N m), RX-28 elsewhere (2.5 N m).
  EXPECT_DOUBLE_EQ(robot().legs[0].joints[1].max_torque, 5.3);
  EXPECT_DOUBLE_EQ(robot().legs[0].joints[0].max_torque, 2.5);
}

TEST(SimMjcf, SlopeIsInTheModelAndRobotStartsOnIt) {
  WorldSpec spec;
  spec.slope_deg = 26.0;
  SimWorld w(generate_mjcf(robot(), spec), robot());
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(w.data()->geom_xmat + 9 * w.ground_geom());
  const Eigen::Vector3d n = R.col(2);
  EXPECT_NEAR(std::acos(n.z()) * 180.0 / 3.14159265358979323846, 26.0, 1e-9);
  EXPECT_LT(n.y(), 0.0);  // the plane rises along +Y: the robot (heading +Y) faces uphill
  EXPECT_NEAR(uphill_direction(spec).dot(Eigen::Vector3d::UnitY()), std::cos(26.0 * 3.14159265358979323846 / 180.0), 1e-12);
  for (std::size_t i = 0; i < kLegs; ++i) {  // every foot within 1 mm of the plane at the start
    const Eigen::Map<const Eigen::Vector3d> p(w.data()->site_xpos + 3 * w.foot_site(i));
    EXPECT_NEAR(p.dot(n), spec.foot_radius, 1e-3) << robot().legs[i].name;
  }
}

TEST(SimMjcf, SlopeDirectionTurnsTheUphillDirection) {
  WorldSpec spec;
  spec.slope_deg = 20.0;
  spec.slope_direction_deg = 90.0;  // uphill to the robot's left (-X)
  const Eigen::Vector3d u = uphill_direction(spec);
  EXPECT_LT(u.x(), -0.9);
  EXPECT_GT(u.z(), 0.3);
  EXPECT_NEAR(slope_normal(spec).dot(u), 0.0, 1e-12);
}

TEST(SimMjcf, BadWorldSpecIsRejectedWithItsName) {
  WorldSpec spec;
  spec.slope_deg = 95.0;
  try {
    (void)generate_mjcf(robot(), spec);
    FAIL() << "no error";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("slope_deg"), std::string::npos) << e.what();
  }
  spec = WorldSpec{};
  spec.foot_friction = std::nan("");
  EXPECT_THROW((void)generate_mjcf(robot(), spec), SimError);
}

TEST(SimMjcf, CorruptModelStringIsAClearError) {
  std::string xml = generate_mjcf(robot(), WorldSpec{});
  xml.resize(xml.size() / 2);  // truncated in the middle of the robot
  try {
    SimWorld w(xml, robot());
    FAIL() << "a truncated model loaded";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo: model does not load"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SimWorld("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>", robot()), MujocoError);
}

TEST(SimMjcf, ModelWithoutTheRobotsJointsIsRejectedByName) {
  try {
    SimWorld w("<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody></mujoco>", robot());
    FAIL() << "loaded";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find(robot().joint(0).name), std::string::npos) << e.what();
  }
}

TEST(SimMjcf, MujocoErrorIsAnExceptionNotAnExit) {
  install_mujoco_handlers();
  try {
    mju_error("injected failure");
    FAIL() << "mju_error returned";
  } catch (const MujocoError& e) {
    EXPECT_STREQ(e.what(), "MuJoCo: injected failure");
  }
  // An error deep inside the engine: a stack too small for one mj_forward overflows in
  // MuJoCo's stack allocator, which reports through mju_error; the exception unwinds through C.
  SimWorld w(generate_mjcf(robot(), WorldSpec{}), robot());
  mjModel* copy = mj_copyModel(nullptr, w.model());
  copy->nstack = 100;
  mjData* d = mj_makeData(copy);
  ASSERT_NE(d, nullptr);
  try {
    mj_forward(copy, d);
    ADD_FAILURE() << "mj_forward did not report the stack overflow";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo: "), std::string::npos);
    std::printf("engine error seen as: %s\n", e.what());
  }
  mj_deleteData(d);
  mj_deleteModel(copy);
}

}  // namespace
}  // namespace hexapod::sim::test
