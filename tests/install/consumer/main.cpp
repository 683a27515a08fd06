// Uses the installed library the way a user's node would: the robot description from the
// installed data files, the stability margin of the standing pose, and a DDS writer of the
// robot's joint states. Prints where the data files were found.
#include <cstdio>
#include <exception>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/core/stability.hpp"
#include "hexapod/dds/context.hpp"
#include "sensor_msgs/msg/JointState.h"

int main() {
  try {
    const std::string robot_file = hexapod::data_path("config/robot.yaml");
    const hexapod::RobotModel model = hexapod::load_robot_model(robot_file);
    hexapod::JointVector q{};
    if (hexapod::standing_pose(model, q) != hexapod::IkStatus::kOk) return 1;
    hexapod::RobotFrames frames;
    hexapod::robot_forward(model, q, frames);
    const hexapod::Vec3 cog = hexapod::robot_cog(model, frames, hexapod::rotation_Rp(0.0, 0.0, 0.0));

    hexapod::dds::ContextOptions options;
    options.qos_file = hexapod::data_path("qos/hexapod_qos.xml");
    options.domain_id = 231;
    hexapod::dds::Context dds(options);
    auto writer = dds.create_writer<sensor_msgs::msg::JointState>(hexapod::dds::topics::kJointStates,
                                                                  hexapod::dds::profiles::kSensorStream.writer);
    std::printf("robot %s\nqos %s\njoints %zu cog_z %.4f m\n", robot_file.c_str(), options.qos_file.c_str(),
                model.joint_names().size(), cog.z());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_consumer: %s\n", e.what());
    return 1;
  }
}
