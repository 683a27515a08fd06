// What hexapod_state_publisher sends, checked against the stability computation itself: /tf_static
// plus /tf compose, from <prefix>G, to the feet in {G} exactly where Eq. 8 puts them; a joint or an
// attitude that is not known is left out, never guessed; the markers draw StabilityState as it is.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "alloc_counter.hpp"
#include "hexapod/core/stability.hpp"
#include "hexapod/service/tf_tree.hpp"
#include "robot.hpp"

namespace hexapod::service {
namespace {

namespace marker = visualization_msgs::msg::Marker_Constants;
namespace support = hexapod_msgs::msg::StabilityState_Constants;

Iso3 to_iso(const geometry_msgs::msg::Transform& t) {
  Iso3 T = Iso3::Identity();
  T.translate(Vec3(t.translation().x(), t.translation().y(), t.translation().z()));
  T.rotate(Eigen::Quaterniond(t.rotation().w(), t.rotation().x(), t.rotation().y(), t.rotation().z()));
  return T;
}

// Every frame's pose in `root`, composing the transforms parent-first (each parent must be known).
std::map<std::string, Iso3> compose(const std::string& root, const tf2_msgs::msg::TFMessage& a,
                                    const tf2_msgs::msg::TFMessage& b) {
  std::map<std::string, Iso3> in_root{{root, Iso3::Identity()}};
  std::vector<const geometry_msgs::msg::TransformStamped*> pending;
  for (const auto* m : {&a, &b})
    for (const auto& t : m->transforms()) pending.push_back(&t);
  for (bool progress = true; progress;) {
    progress = false;
    for (auto it = pending.begin(); it != pending.end();) {
      const auto parent = in_root.find((*it)->header().frame_id());
      if (parent == in_root.end()) {
        ++it;
        continue;
      }
      in_root[(*it)->child_frame_id()] = parent->second * to_iso((*it)->transform());
      it = pending.erase(it);
      progress = true;
    }
  }
  return in_root;
}

class TfTreeTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(standing_pose(test::robot(), q_), IkStatus::kOk); }
  TfTree tree_{test::robot(), "r1/"};
  JointVector q_{};
  builtin_interfaces::msg::Time stamp_;
};

TEST_F(TfTreeTest, StaticFramesAreTheFixedJointsUnderThePrefix) {
  tf2_msgs::msg::TFMessage fixed;
  tree_.fill_static(stamp_, fixed);
  ASSERT_EQ(fixed.transforms().size(), 1u + 2 * kLegs);  // imu_link, each leg's mount and foot
  std::set<std::string> children;
  for (const auto& t : fixed.transforms()) {
    EXPECT_EQ(t.header().frame_id().rfind("r1/", 0), 0u) << t.header().frame_id();
    children.insert(t.child_frame_id());
  }
  EXPECT_TRUE(children.count("r1/imu_link"));
  for (const auto& leg : test::robot().legs) {
    EXPECT_TRUE(children.count("r1/" + leg.name + "_mount_link")) << leg.name;
    EXPECT_TRUE(children.count("r1/" + leg.name + "_foot")) << leg.name;
  }
}

// The feet TF gives in G are Eq. 8's: R_p times the feet of the D-H chain in {0}.
TEST_F(TfTreeTest, TheTreeFromGPutsTheFeetWhereTheStabilityComputationDoes) {
  const double gamma = 0.2, beta = -0.35;
  q_[4] += 0.3;  // not only the standing pose
  tf2_msgs::msg::TFMessage fixed, moving;
  tree_.fill_static(stamp_, fixed);
  EXPECT_EQ(tree_.fill_dynamic(q_, true, gamma, beta, stamp_, moving), kJoints + 1);
  const auto in_G = compose("r1/G", fixed, moving);
  const Mat3 R_p = rotation_Rp(gamma, beta, 0.0);
  for (std::size_t leg = 0; leg < kLegs; ++leg) {
    const auto& spec = test::robot().legs[leg];
    const Vec3 want = R_p * foot_position(spec, leg_angles(q_, leg));
    ASSERT_TRUE(in_G.count("r1/" + spec.name + "_foot")) << spec.name;
    EXPECT_LT((in_G.at("r1/" + spec.name + "_foot").translation() - want).norm(), 1e-12) << spec.name;
  }
  // base_link is X forward: frame {0}'s Y axis, turned by R_p.
  EXPECT_LT((in_G.at("r1/base_link").rotation() * Vec3::UnitX() - R_p * Vec3::UnitY()).norm(), 1e-12);
}

TEST_F(TfTreeTest, AnUnknownJointOrAttitudeIsLeftOutNotGuessed) {
  tf2_msgs::msg::TFMessage fixed, moving;
  tree_.fill_static(stamp_, fixed);
  q_[7] = std::nan("");
  EXPECT_EQ(tree_.fill_dynamic(q_, true, 0.0, 0.0, stamp_, moving), kJoints);
  for (const auto& t : moving.transforms()) EXPECT_NE(t.child_frame_id(), "r1/" + test::robot().joint(7).name + "_link");
  EXPECT_EQ(tree_.fill_dynamic(q_, false, 0.0, 0.0, stamp_, moving), kJoints - 1);
  for (const auto& t : moving.transforms()) EXPECT_NE(t.child_frame_id(), "r1/base_link");
  EXPECT_EQ(tree_.fill_dynamic(q_, true, std::nan(""), 0.0, stamp_, moving), kJoints - 1);
}

TEST_F(TfTreeTest, FillingTfEveryCycleAllocatesNothing) {
  tf2_msgs::msg::TFMessage moving;
  tree_.fill_dynamic(q_, true, 0.1, 0.1, stamp_, moving);
  test::alloc_counting(true);
  for (int k = 0; k < 200; ++k) {
    q_[k % kJoints] += 1e-3;
    tree_.fill_dynamic(q_, true, 0.1, 0.1 + 1e-3 * k, stamp_, moving);
  }
  test::alloc_counting(false);
  EXPECT_EQ(test::allocations(), 0u);
}

TEST(FramePrefix, IsTheNamespaceWithASlash) {
  EXPECT_EQ(frame_prefix_for("hexapod"), "hexapod/");
  EXPECT_EQ(frame_prefix_for("/fleet/r1"), "fleet/r1/");
  EXPECT_EQ(frame_prefix_for(""), "");
}

TEST_F(TfTreeTest, SupportHeightIsTheSupportingFeetsMeanHeightInG) {
  const double z0 = neutral_foot(test::robot(), 0).z();
  EXPECT_NEAR(support_height(test::robot(), q_, 0.0, 0.0, 0x3f), z0, 1e-9);        // all six legs
  EXPECT_NEAR(support_height(test::robot(), q_, 0.0, 0.0, 0x3f & ~0x12), z0, 1e-9);  // ripple: two in the air
  EXPECT_TRUE(std::isnan(support_height(test::robot(), q_, 0.0, 0.0, 0)));
}

hexapod_msgs::msg::StabilityState stable_state() {
  hexapod_msgs::msg::StabilityState s;
  s.supporting_set(support::SET_A);
  for (auto [x, y] : {std::pair{0.1, 0.0}, {-0.05, 0.09}, {-0.05, -0.09}}) {
    geometry_msgs::msg::Point32 p;
    p.x(static_cast<float>(x));
    p.y(static_cast<float>(y));
    s.support_polygon().points().push_back(p);
  }
  s.cog_projection().x(0.01);
  s.ideal_cog().x(0.0);
  s.stability_margin(0.0341);
  s.statically_stable(true);
  return s;
}

TEST(StabilityMarkers, DrawThePolygonBothCogsTheErrorAndTheMargin) {
  visualization_msgs::msg::MarkerArray out;
  fill_stability_markers(stable_state(), "r1/G", -0.12, out);
  ASSERT_EQ(out.markers().size(), 5u);
  std::map<std::int32_t, int> types;
  for (const auto& m : out.markers()) {
    EXPECT_EQ(m.header().frame_id(), "r1/G");
    ++types[m.type()];
  }
  EXPECT_EQ(types[marker::LINE_STRIP], 1);
  EXPECT_EQ(types[marker::SPHERE], 2);
  EXPECT_EQ(types[marker::ARROW], 1);
  EXPECT_EQ(types[marker::TEXT_VIEW_FACING], 1);
  const auto& polygon = out.markers()[0];
  ASSERT_EQ(polygon.points().size(), 4u);  // closed
  EXPECT_DOUBLE_EQ(polygon.points().front().x(), polygon.points().back().x());
  EXPECT_DOUBLE_EQ(polygon.points()[1].z(), -0.12);
  EXPECT_GT(polygon.color().g(), polygon.color().r());  // stable: green
  EXPECT_NEAR(out.markers()[1].pose().position().x(), 0.01, 1e-12);
  EXPECT_EQ(out.markers()[4].text(), "margin 34.1 mm");
}

TEST(StabilityMarkers, UnstableIsRedAndRelaxedIsOnlyText) {
  auto s = stable_state();
  s.statically_stable(false);
  s.stability_margin(-0.004);
  visualization_msgs::msg::MarkerArray out;
  fill_stability_markers(s, "G", 0.0, out);
  EXPECT_GT(out.markers()[0].color().r(), out.markers()[0].color().g());
  s.supporting_set(support::NO_SUPPORT);
  s.support_polygon().points().clear();
  fill_stability_markers(s, "G", std::nan(""), out);
  ASSERT_EQ(out.markers().size(), 1u);
  EXPECT_EQ(out.markers()[0].text(), "no support (relaxed)");
}

}  // namespace
}  // namespace hexapod::service
