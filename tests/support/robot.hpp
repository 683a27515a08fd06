// The robot description the tests run against: config/robot.yaml of the source tree, loaded once.
#pragma once

#include "hexapod/core/model.hpp"

namespace hexapod::test {

inline const RobotModel& robot() {
  static const RobotModel m = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  return m;
}

}  // namespace hexapod::test
