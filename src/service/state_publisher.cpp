#include "hexapod/service/state_publisher.hpp"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/rate_limited_log.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/waiter.hpp"
#include "hexapod/service/convert.hpp"
#include "hexapod/service/rejections.hpp"
#include "hexapod/service/tf_tree.hpp"
#include "hexapod/urdf/urdf.hpp"

namespace hexapod::service {
namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;
namespace topics = dds::topics;

double seconds(const builtin_interfaces::msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }

}  // namespace

struct StatePublisher::Impl {
  Impl(StatePublisherOptions opt, const RobotModel& m)
      : o(std::move(opt)), model(m), tree(model, o.frame_prefix.value_or(frame_prefix_for(o.common.ros_namespace))),
        dds(context_options(o.common)),
        js_reader(dds.create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader)),
        imu_reader(dds.create_reader<sensor_msgs::msg::Imu>(topics::kImu, profiles::kSensorStream.reader)),
        stability_reader(dds.create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kState.reader)),
        description_writer(dds.create_writer<std_msgs::msg::String>(topics::kRobotDescription, profiles::kLatchedWriter)),
        tf_static_writer(dds.create_writer<tf2_msgs::msg::TFMessage>(topics::kTfStatic, profiles::kLatchedWriter)),
        tf_writer(dds.create_writer<tf2_msgs::msg::TFMessage>(topics::kTf, profiles::kTfWriter)),
        markers_writer(dds.create_writer<visualization_msgs::msg::MarkerArray>(topics::kStabilityMarkers, profiles::kMarkersWriter)) {
    waiter.attach(js_reader);
    waiter.attach(imu_reader);
    waiter.attach(stability_reader);
    period = std::chrono::duration<double>(o.common.period()).count();
    q.fill(std::nan(""));
  }

  void publish_description() {
    std_msgs::msg::String urdf;
    urdf.data(interop::make_urdf(model, o.robot_name));
    tf2_msgs::msg::TFMessage fixed;
    tree.fill_static(dds::ros_now(), fixed);
    if (!description_writer.write(urdf) || !tf_static_writer.write(fixed))
      throw dds::DdsError("cannot write robot_description or /tf_static");
    spdlog::info("hexapod_state_publisher: robot_description ({} bytes) and /tf_static ({} frames) under prefix '{}'",
                 urdf.data().size(), fixed.transforms().size(), tree.prefix());
  }

  // The joint state's names must be the robot description's; a NaN position is kept (that joint
  // is left out of /tf).
  bool take_joint_state() {
    if (!js_reader.take_latest(js)) return false;
    std::string why;
    if (js.position().size() != kJoints) why = "expected " + std::to_string(kJoints) + " positions";
    for (std::size_t k = 0; why.empty() && k < js.name().size(); ++k)
      if (js.name().size() != kJoints || js.name()[k] != model.joint(k).name) why = "joint names differ from the robot description's";
    if (!why.empty()) {
      ++rejected;
      bad_state_log.warn("hexapod_state_publisher: joint state refused: " + why);
      have_js = false;
      return false;
    }
    for (std::size_t k = 0; k < kJoints; ++k) q[k] = js.position()[k];
    js_stamp = seconds(js.header().stamp());
    have_js = true;
    return true;
  }

  void take_imu() {
    if (!imu_reader.take_latest(imu)) return;
    imu_ok = decode_imu(imu, gamma, beta).empty();
    imu_stamp = seconds(imu.header().stamp());
  }

  bool attitude_fresh() const { return imu_ok && std::abs(js_stamp - imu_stamp) <= kMissedPeriods * period; }

  void publish_tf() {
    const bool attitude = attitude_fresh();
    const std::size_t n = tree.fill_dynamic(q, attitude, gamma, beta, js.header().stamp(), tf);
    if (!attitude) ++tf_without_attitude;
    skipped_joints += kJoints - (n - (attitude ? 1 : 0));
    if (tf_writer.write(tf)) ++tf_published;
  }

  void publish_markers() {
    double ground = std::nan("");
    if (have_js && attitude_fresh() && std::abs(seconds(stability.header().stamp()) - js_stamp) <= kMissedPeriods * period)
      ground = support_height(model, q, gamma, beta, stability.supporting_legs());
    fill_stability_markers(stability, tree.frame("G"), ground, markers);
    if (markers_writer.write(markers)) ++markers_published;
  }

  int run() {
    publish_description();
    const auto t0 = Clock::now();
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(period));
    while (true) {
      if (waiter.wait(wait) == dds::WaitResult::kStopped) break;
      take_imu();
      if (take_joint_state()) publish_tf();
      if (stability_reader.take_latest(stability)) publish_markers();
      if (o.common.duration > 0.0 && std::chrono::duration<double>(Clock::now() - t0).count() >= o.common.duration) break;
    }
    nlohmann::json j{{"tf_published", tf_published},
                     {"tf_without_attitude", tf_without_attitude},
                     {"joint_transforms_skipped", skipped_joints},
                     {"joint_states_rejected", rejected},
                     {"markers_published", markers_published},
                     {"frame_prefix", tree.prefix()},
                     {"samples_rejected", rejections_json(dds.rejections())}};
    write_summary(o.common, j.dump());
    return kExitOk;
  }

  StatePublisherOptions o;
  const RobotModel& model;
  TfTree tree;
  dds::Context dds;
  dds::Reader<sensor_msgs::msg::JointState> js_reader;
  dds::Reader<sensor_msgs::msg::Imu> imu_reader;
  dds::Reader<hexapod_msgs::msg::StabilityState> stability_reader;
  dds::Writer<std_msgs::msg::String> description_writer;
  dds::Writer<tf2_msgs::msg::TFMessage> tf_static_writer;
  dds::Writer<tf2_msgs::msg::TFMessage> tf_writer;
  dds::Writer<visualization_msgs::msg::MarkerArray> markers_writer;
  dds::Waiter waiter;
  dds::RateLimitedLog bad_state_log;
  double period = 0.02;

  sensor_msgs::msg::JointState js;
  sensor_msgs::msg::Imu imu;
  hexapod_msgs::msg::StabilityState stability;
  tf2_msgs::msg::TFMessage tf;
  visualization_msgs::msg::MarkerArray markers;
  JointVector q{};
  bool have_js = false, imu_ok = false;
  double js_stamp = 0.0, imu_stamp = 0.0, gamma = 0.0, beta = 0.0;
  std::uint64_t tf_published = 0, tf_without_attitude = 0, skipped_joints = 0, rejected = 0, markers_published = 0;
};

StatePublisher::StatePublisher(StatePublisherOptions options, const RobotModel& model)
    : impl_(std::make_unique<Impl>(std::move(options), model)) {}
StatePublisher::~StatePublisher() = default;
int StatePublisher::run() { return impl_->run(); }
void StatePublisher::stop() { impl_->waiter.stop(); }

}  // namespace hexapod::service
