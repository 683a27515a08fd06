// Fills a GaitCommand and a StabilityState through the C++ types rosidl_generator_cpp made from
// idl/hexapod_msgs, prints them with the generated to_yaml(), and does the same for a GaitCommand
// through the C types and library of rosidl_generator_c: three YAML documents, which
// tests/ros2/check_ws.py checks.
#include <hexapod_msgs/msg/gait_command.h>
#include <hexapod_msgs/msg/gait_command.hpp>
#include <hexapod_msgs/msg/stability_state.hpp>
#include <rosidl_runtime_c/string_functions.h>

#include <cstdio>
#include <iostream>

int main() {
  hexapod_msgs::msg::GaitCommand cmd;
  cmd.header.stamp.sec = 12;
  cmd.header.stamp.nanosec = 500000000;
  cmd.header.frame_id = "base_link";
  cmd.command = hexapod_msgs::msg::GaitCommand::WALK;
  cmd.step_length = 0.04;
  cmd.step_height = 0.03;
  cmd.period = 1.6;
  cmd.controller = hexapod_msgs::msg::GaitCommand::CONTROLLER_FUZZY_PD;
  cmd.command_id = 7;
  cmd.lease_duration = 5.0;
  std::cout << "--- # " << rosidl_generator_traits::name<hexapod_msgs::msg::GaitCommand>() << "\n"
            << hexapod_msgs::msg::to_yaml(cmd);

  hexapod_msgs::msg::StabilityState st;
  st.header.frame_id = "G";
  st.cog.x = 0.002;
  st.cog.z = 0.14;
  for (auto [x, y] : {std::pair{0.2f, 0.1f}, std::pair{-0.2f, 0.1f}, std::pair{0.0f, -0.15f}}) {
    geometry_msgs::msg::Point32 p;
    p.x = x;
    p.y = y;
    st.support_polygon.points.push_back(p);
  }
  st.stability_margin = 0.031;
  st.supporting_set = hexapod_msgs::msg::StabilityState::SET_A;
  st.statically_stable = true;
  std::cout << "--- # " << rosidl_generator_traits::name<hexapod_msgs::msg::StabilityState>() << "\n"
            << hexapod_msgs::msg::to_yaml(st);

  hexapod_msgs__msg__GaitCommand* c = hexapod_msgs__msg__GaitCommand__create();
  if (c == nullptr || !rosidl_runtime_c__String__assign(&c->header.frame_id, "base_link")) {
    std::fprintf(stderr, "print_msgs: the C GaitCommand could not be created\n");
    return 1;
  }
  c->command = hexapod_msgs__msg__GaitCommand__STOP;
  c->command_id = 8;
  std::printf("--- # C hexapod_msgs__msg__GaitCommand\ncommand: %u\ncommand_id: %u\nframe_id: %s\n",
              static_cast<unsigned>(c->command), static_cast<unsigned>(c->command_id),
              c->header.frame_id.data);
  hexapod_msgs__msg__GaitCommand__destroy(c);
  return 0;
}
