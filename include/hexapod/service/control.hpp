// The control service: subscribes joint states, IMU and gait commands; runs the control core
// once per joint state; publishes joint commands, stability and gait state.
//
// Deadlines (docs/topics-and-qos.md, "Deadlines and faults"): joint states or IMU missing for 3 periods -> the
// gait holds its stance, GaitState carries the fault and its reason, and walking resumes only
// on a new command once data is back. Commands are validated and answered in GaitState.
#pragma once

#include <memory>
#include <string>

#include "hexapod/core/model.hpp"
#include "hexapod/core/posture.hpp"
#include "hexapod/service/fuzzy_schedule.hpp"  // what control_main loads the rule base with
#include "hexapod/service/options.hpp"

namespace hexapod::service {

struct ControlOptions {
  CommonOptions common;
  ControllerMode controller = ControllerMode::kFuzzy;
  PostureOptions posture;  // posture.law_override: --posture-law instead of the robot description's
  std::string fuzzy_file;  // FLL rule base, default config/fuzzy_pd.fll
  bool auto_stand = false; // stand up as soon as joint states arrive
  // The gateway runs --lockstep (it steps only when this service answers): the IMU's age is judged
  // on the robot's clock (the stamps), and a silent gateway after lockstep_timeout s of wall time,
  // since a host that deschedules either process for 3 periods stalls the simulation, not the data.
  bool lockstep = false;
  double lockstep_timeout = 2.0;
};

class ControlService {
 public:
  ControlService(ControlOptions options, const RobotModel& model, const GainSchedule* fuzzy);
  ~ControlService();
  int run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::service
