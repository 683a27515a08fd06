// Lockstep (hexapod_experiment's DDS engine): the gateway steps only when the control service has
// answered, so a host that deschedules a process stalls the simulation, not the data. Seen on a
// loaded CI machine: a 60 ms stall of the gateway became "IMU missed its deadline", the stance was
// held for the rest of the run, and the headline run's figures were those of a held robot.
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>

#include "robot_fixture.hpp"

namespace hexapod::system_test {
namespace {

class Lockstep : public RobotFixture {
 protected:
  // Walks, then stops the gateway's process for `stall` `times` times; returns the first fault
  // reason GaitState reported, or "held" for a hold without one seen ("" if neither).
  std::string stall_while_walking(std::chrono::milliseconds stall, int times) {
    auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
    EXPECT_EQ(stand_when_ready(), 0);
    // Lockstep loopback runs ~80x real time: a lease of simulated seconds lasts under a minute.
    EXPECT_EQ(cmd({"walk", "--background", "--for", "3600"}), 0);
    hexapod_msgs::msg::GaitState g;
    std::string fault;
    auto watch_for = [&](std::chrono::milliseconds d) {
      for (const auto end = Clock::now() + d; Clock::now() < end;) {
        while (gait.take_latest(g)) {
          if (g.fault() && fault.empty()) fault = g.fault_reason();
          if (g.phase() == kHold && fault.empty()) fault = "held";
        }
        std::this_thread::sleep_for(milliseconds(2));
      }
    };
    // Ticking: the stability the control computes each period says it walks. (The gateway's
    // first state can still be lost to discovery; lockstep then resumes after its 2 s timeout.)
    EXPECT_TRUE(wait_walking(std::chrono::seconds(5))) << "the lockstep loop never walked";
    watch_for(milliseconds(300));
    EXPECT_EQ(fault, "") << "faulted before any stall";
    for (int k = 0; k < times; ++k) {
      gateway_->signal(SIGSTOP);
      watch_for(stall);
      gateway_->signal(SIGCONT);
      watch_for(milliseconds(200));
    }
    return fault;
  }
  // The first state waits for the control's reader: one lost to discovery would stall the
  // lockstep for its 2 s timeout.
  void start_lockstep_gateway() { start_gateway({"--lockstep", "--wait-subscribers", "1"}); }
  static constexpr std::uint8_t kHold = 5;  // GaitState PHASE_HOLD
};

TEST_F(Lockstep, StallsOfTheGatewayProcessAreNotASensorFault) {
  start_lockstep_gateway();
  start_control({"--lockstep", "--lockstep-timeout", "1"});
  EXPECT_EQ(stall_while_walking(milliseconds(250), 4), "");  // 12 periods each, 4 times
}

TEST_F(Lockstep, AGatewaySilentPastTheLockstepTimeoutIsStillAFault) {
  start_lockstep_gateway();
  start_control({"--lockstep", "--lockstep-timeout", "1"});
  const std::string fault = stall_while_walking(milliseconds(1600), 1);
  EXPECT_NE(fault.find("joint states"), std::string::npos) << fault;
}

// The converse, so the first test shows what --lockstep changes: the control without it judges
// the same stall on the wall clock (3 periods) and holds.
TEST_F(Lockstep, WithoutTheFlagTheSameStallHoldsTheStance) {
  start_lockstep_gateway();
  start_control();
  EXPECT_NE(stall_while_walking(milliseconds(250), 1), "");
}

}  // namespace
}  // namespace hexapod::system_test
