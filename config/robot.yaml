# hexapod-dds robot description: the single source of truth read by every service, the
# simulator model generator and the URDF generator. Units: metres, kilograms, degrees (keys
# ending in _deg), seconds. Frame {0}: centre of the chest, Y0 forward (direction of motion),
# Z0 up. Values from the paper (Section 2): hexagon side 5 cm, leg 21 cm, total mass 2.8 kg,
# coxa and tibia RX-28, femur RX-64. Values the paper does not give are marked "chosen".
name: hexapod
body_mass: 1.0            # kg, m_0; chosen so that the total is 2.8 kg (six legs of 0.3 kg)

# D-H rows 2..4 of Table 2 shared by all legs (row 1 is each leg's mount, below).
# Physically consistent coxa-femur-tibia leg: the coxa turns about the vertical z1, the femur and
# tibia about horizontal axes (alpha_2 = 90 deg). The paper's printed matrices use alpha_1 =
# alpha_2 = 90 deg, which puts the coxa axis horizontal; see docs/method.md, "Kinematics".
# Link split of the 21 cm leg (chosen): coxa 3.5, femur 6.5, tibia 11 cm.
dh:
  - {joint: coxa,  theta_offset_deg: 0, d: 0, a: 0.035, alpha_deg: 90}
  - {joint: femur, theta_offset_deg: 0, d: 0, a: 0.065, alpha_deg: 0}
  - {joint: tibia, theta_offset_deg: 0, d: 0, a: 0.110, alpha_deg: 0}

# Per joint type: limits on q (chosen inside the RX servos' 300 deg range so that the leg clears
# the body and stays in front of its neighbours), servo type, link mass m_ij and bias_j
# (chosen: servo plus bracket, COG at mid-link).
joints:
  coxa:  {lower_deg: -45, upper_deg: 45,  servo: RX-28, mass: 0.080, bias: 0.0175}
  femur: {lower_deg: -90, upper_deg: 75,  servo: RX-64, mass: 0.140, bias: 0.0325}
  tibia: {lower_deg: -150, upper_deg: 0,  servo: RX-28, mass: 0.080, bias: 0.055}

servos:   # datasheet figures at 12 V
  RX-28: {max_torque: 2.5, max_velocity_deg_s: 360}
  RX-64: {max_torque: 5.3, max_velocity_deg_s: 280}

# The servos' position loop (hexapod/servo/position_loop.hpp, one model for the simulator and the
# bus emulator): control-table values the Dynamixel gateway writes to every servo at start-up, in
# register units. All are the ROBOTIS e-manual's initial values for the RX-28 and RX-64
# (https://emanual.robotis.com/docs/en/dxl/rx/rx-28/, .../rx-64/): Compliance Margin 1 (26-27,
# position units: 0.29 deg), Compliance Slope 32 (28-29, 7 steps; 32 ramps the torque over 32 units
# = 9.4 deg), Punch 32 (48-49, of 1023 x stall torque), Torque Limit 1023 (34-35). backlash_deg is
# not a register and the RX manuals give none: chosen as the MX-64 e-manual's 20 arcmin (same case,
# 200:1 gears). hexapod_gateway's --compliance-margin, --compliance-slope, --punch, --torque-limit
# and --backlash-deg override these for both types. alarm_led and alarm_shutdown (17, 18, EEPROM)
# are the factory 36 = overheating | overload, which the gateway's fault policy relies on
# (docs/hardware.md); it writes them only where they differ, and reads every value back.
servo_control:
  RX-28: {cw_compliance_margin: 1, ccw_compliance_margin: 1, cw_compliance_slope: 32, ccw_compliance_slope: 32,
          punch: 32, torque_limit: 1023, backlash_deg: 0.33, alarm_led: 36, alarm_shutdown: 36}
  RX-64: {cw_compliance_margin: 1, ccw_compliance_margin: 1, cw_compliance_slope: 32, ccw_compliance_slope: 32,
          punch: 32, torque_limit: 1023, backlash_deg: 0.33, alarm_led: 36, alarm_shutdown: 36}

# Legs on the hexagon's vertices (circumradius = side = 5 cm). mount_angle_deg is theta_1,
# measured from X0 (right) towards Y0 (forward). servo_ids are coxa, femur, tibia; direction
# and zero_offset_deg map q to the servo's own angle (servo = direction * q + zero_offset).
legs:
  - {name: FL1, mount_angle_deg: 120,  mount_radius: 0.05, servo_ids: [1, 2, 3],    direction: [1, 1, 1],   zero_offset_deg: [0, 0, 0]}
  - {name: FL2, mount_angle_deg: 180,  mount_radius: 0.05, servo_ids: [4, 5, 6],    direction: [1, 1, 1],   zero_offset_deg: [0, 0, 0]}
  - {name: FL3, mount_angle_deg: -120, mount_radius: 0.05, servo_ids: [7, 8, 9],    direction: [1, 1, 1],   zero_offset_deg: [0, 0, 0]}
  - {name: FR1, mount_angle_deg: 60,   mount_radius: 0.05, servo_ids: [10, 11, 12], direction: [1, -1, -1], zero_offset_deg: [0, 0, 0]}
  - {name: FR2, mount_angle_deg: 0,    mount_radius: 0.05, servo_ids: [13, 14, 15], direction: [1, -1, -1], zero_offset_deg: [0, 0, 0]}
  - {name: FR3, mount_angle_deg: -60,  mount_radius: 0.05, servo_ids: [16, 17, 18], direction: [1, -1, -1], zero_offset_deg: [0, 0, 0]}

tripod:
  set_a: [FR1, FL2, FR3]
  set_b: [FL1, FR2, FL3]

# Section 3.3: how the compensation angle theta_c (the integral of Eqs. 13-14) reaches the joints.
#   leg_angles: the paper's mapping, delta-theta_x to FR2's theta_3/theta_4, delta-theta_y to FL1's
#               and FL3's, with the signs below (tests/core/test_posture.cpp proves each moves
#               the projected COG towards the ideal COG). It tilts the body over its feet, which
#               with this leg moves the COG too little on 18-26 deg (docs/experiments.md).
#   body_shift: the body moves over its feet by shift_per_rad * theta_c along X0 and Y0 through
#               every leg's inverse kinematics, limited to what all legs can reach.
# law: how Eqs. 13-14 give theta_c (src/core/posture.cpp).
#   positional:  the paper's: delta-theta is the compensation angle itself (deg, e in mm)
#   integrating: delta-theta is a rate (deg/s) integrated into theta_c
# hexapod_control and hexapod_experiment take --posture-law to override it.
compensation:
  mode: body_shift
  law: integrating
  shift_per_rad: 0.065    # m per rad: the femur length, so theta_c stays a femur-sized angle
  max_deg: 80             # |theta_c| bound per axis (the legs' workspace limits the shift first)
  x: [{leg: FR2, sign: 1}]
  y: [{leg: FL1, sign: 1}, {leg: FL3, sign: -1}]

gait:
  stance_height: 0.12     # m, frame {0} (chest centre) above the foot plane; chosen: the paper's 15-22 cm
                          # is the body's height; lower leaves the legs room to shift the body uphill
  stance_radius: 0.15     # m, foot distance from the body centre when standing
  step_length: 0.05       # m
  step_height: 0.03       # m
  period: 1.6             # s, one cycle of steps 2, 3, 4
  epsilon: 0.006          # m, the guard region of Fig. 20 (Table 3's epsilon)
  handover: 0.06          # s, ripple and wave: a foot lands handover/2 before the next lifts and that one
                          # lifts handover/2 late, so a landing the servos' lag delays never leaves fewer
                          # feet down than planned (docs/experiments.md "Gaits on slopes": 0, 0.04-0.1 s)
  periodic_target: support  # ripple and wave centre the COG on the feet down at the moment (or: stance)
  guard_timeout: 12.0     # s, longest wait in step 2 before the gait stops with a fault (the first
                          # step 2 on 26 deg needs about 3-7 s to centre the COG, by gains)

safety:
  hold_limit: 10.0        # s, longest the gateway holds with torque on (a fault, a second writer, no
                          # commands, a relaxed new control) before it sits the robot down
  sit_speed: 0.02         # m/s, the body's descent in that sit (feet stay where they are)
  sit_height: 0.035       # m, chest centre above the feet's plane where the sit ends and torque goes
                          # off: 2 cm above the chest's 1.5 cm half thickness
