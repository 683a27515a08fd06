// The JY-901's stream as the robot's IMU: WIT frames (protocol/wit.hpp, a pure codec) folded into
// the hardware's ImuSample, and when the stream went stale. The Dynamixel backend's IMU link runs it.
#pragma once

#include "hexapod/hw/hardware.hpp"
#include "hexapod/protocol/wit.hpp"

namespace hexapod::wit {

// Folds frames into an ImuSample and tells when the stream went stale.
class ImuTracker {
 public:
  explicit ImuTracker(double stale_timeout = 0.2) : stale_timeout_(stale_timeout) {}
  void apply(const WitFrame& f, double now);
  // The sample as of now: valid only with a recent attitude frame, and once the device has sent
  // quaternions (which then give the orientation), only with a recent quaternion frame: a
  // quaternion stream that stops while angle frames go on would leave the orientation frozen.
  const hw::ImuSample& sample(double now);
  bool stale(double now) const;
  double last_frame_time() const { return last_frame_; }
  double temperature() const { return temperature_; }  // deg C, from the acceleration frame
  bool has_quaternion() const { return have_quaternion_; }

 private:
  hw::ImuSample sample_;
  double stale_timeout_;
  double last_frame_ = -1e300;
  double last_attitude_ = -1e300;
  double last_quaternion_ = -1e300;
  double temperature_ = 0.0;
  bool have_quaternion_ = false;
};

}  // namespace hexapod::wit
