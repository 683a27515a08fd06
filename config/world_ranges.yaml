# What a seed draws for a randomised world (hexapod_experiment --world randomised): how a real
# robot and incline differ from config/robot.yaml and the nominal simulated world. Each quantity
# is drawn uniformly in [min, max] from the seed alone, so every controller given one seed walks in
# the same world (paired comparisons). The controller always runs the nominal description: these
# change only the physics and the sensors. Units are in the key names.
foot_friction:        # sliding mu, foot pad on the ground
  min: 0.5            # rubber on dusty or painted board; the model's 0.9 is rubber on wood. tan(26 deg)
  max: 1.0            #   is 0.49: below 0.5 no gait can hold 26 deg (PLATFORM.md: mu >= tan + 0.03)
link_mass_scale:      # each link's mass m_ij, drawn per link
  min: 0.9            # +-10 %: servo horns, screws, cables, brackets that the description rounds
  max: 1.1
body_mass_scale:      # the chest m_0 (controller board, battery, IMU)
  min: 0.9
  max: 1.1
body_com_offset_m:    # the chest's centre of mass in {0}, per axis x, y, z
  min: -0.01          # +-10 mm: a battery or board off centre; the support polygon's inradius
  max: 0.01           #   is about 10 cm, so this moves the COG by a tenth of it
imu_bias_deg:         # constant error of gamma, beta, phi, per axis
  min: -1.0           # the JY-901's static accuracy (0.05 deg) plus mounting on a 3D-printed
  max: 1.0            #   bracket and the Arduino's calibration: a degree is what one sees
control_latency_periods:  # from a command's write to the servos, in control periods
  min: 0.0            # 0: a quiet bus; 2: the RS-485 bus at its 18-servo budget plus the
  max: 2.0            #   Arduino's UART relay (the gateway's default models 1)
compliance_slope_scale:   # RX compliance slope (cw and ccw), x the robot.yaml value
  min: 0.5            # the e-manual's steps (2^n): one step softer or stiffer than 32
  max: 2.0
punch_scale:          # RX punch, x the robot.yaml value
  min: 0.5
  max: 1.5
backlash_scale:       # gear backlash, x the robot.yaml value (0.33 deg)
  min: 0.5            # new gears to worn ones
  max: 2.0
ground_roughness_m:   # the ground's bumps (a height field, 5 cm grid): within +-this
  min: 0.0
  max: 0.005          # +-5 mm: boards, grit, a carpet's seams
slope_offset_deg:     # the incline as built against as set
  min: -1.0           # +-1 deg: an inclinometer's reading of a board ramp
  max: 1.0
