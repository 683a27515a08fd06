# hexapod-dds on the robot's board (docker/README.md). From the repository root:
#   docker compose -f docker/compose.yaml --profile robot up -d              real robot
#   docker compose -f docker/compose.yaml --profile robot --profile monitor up -d   ... and a monitor
#   docker compose -f docker/compose.yaml --profile sim up                   simulated robot
# Host network: the services talk UDP (the default profile) to each other, to tools on the host and
# to other machines. Host IPC is there for HEXAPOD_PROFILE=hexapod_participant_shm (shared memory).
# qos/ and config/ are mounted: edit them and `docker compose restart`, no rebuild.
# The robot profile runs secured (docs/security.md): `scripts/make-certs.sh certs` at the repository
# root (or HEXAPOD_CERTS=DIR), and each service gets only its own directory of it, read-only:
# its key and certificate, the two CA certificates, governance and its permissions. certs/ca/ (the
# CA keys) is never mounted; keep it off the robot. The image's user (uid 10001) must be able to
# read the key: `sudo chown -R 10001 certs/gateway certs/control certs/monitor certs/state_publisher`.
name: hexapod

x-service: &service
  image: ${HEXAPOD_IMAGE:-hexapod-dds:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  network_mode: host
  ipc: host
  restart: unless-stopped
  environment:
    ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
    HEXAPOD_NAMESPACE: ${HEXAPOD_NAMESPACE:-hexapod}
    HEXAPOD_PROFILE: ${HEXAPOD_PROFILE:-hexapod_participant}
    HEXAPOD_QOS_FILE: /opt/hexapod/qos/hexapod_qos.xml
    HEXAPOD_ROBOT_FILE: /opt/hexapod/config/robot.yaml
    HEXAPOD_FUZZY_FILE: /opt/hexapod/config/fuzzy_pd.fll
  volumes:
    - ../qos:/opt/hexapod/qos:ro
    - ../config:/opt/hexapod/config:ro
  # The services try SCHED_FIFO (gateway 50, control 49); as the image's non-root user they may
  # only with an RLIMIT_RTPRIO that high. Without it they run at normal priority and log it.
  ulimits:
    rtprio: 50
  stop_grace_period: 10s  # on SIGTERM the gateway goes to the safe pose (1 s), then rest (3 s), torque off

services:
  # --- the real robot: Dynamixel bus on /dev/ttyUSB0, JY-901 through the Arduino on /dev/ttyACM0 ---
  gateway:
    <<: *service
    profiles: [robot]
    command: [gateway, --backend, dynamixel, --servo-port, /dev/ttyUSB0, --imu-port, /dev/ttyACM0,
              --period-ms, "40", --secure, /opt/hexapod/certs]
    volumes:
      - ../qos:/opt/hexapod/qos:ro
      - ../config:/opt/hexapod/config:ro
      - ${HEXAPOD_CERTS:-../certs}/gateway:/opt/hexapod/certs/gateway:ro
    devices:
      - ${HEXAPOD_SERVO_DEVICE:-/dev/ttyUSB0}:/dev/ttyUSB0
      - ${HEXAPOD_IMU_DEVICE:-/dev/ttyACM0}:/dev/ttyACM0
    # The image's user is in the image's dialout (gid 20, Debian's); a host whose serial devices
    # belong to another gid sets DIALOUT_GID to it.
    group_add:
      - "${DIALOUT_GID:-20}"
  control:
    <<: *service
    profiles: [robot]
    command: [control, --controller, fuzzy, --period-ms, "40", --secure, /opt/hexapod/certs]
    volumes:
      - ../qos:/opt/hexapod/qos:ro
      - ../config:/opt/hexapod/config:ro
      - ${HEXAPOD_CERTS:-../certs}/control:/opt/hexapod/certs/control:ro
  # URDF, /tf, /tf_static and the stability markers for RViz or Foxglove on another machine
  # (docs/interop.md); reads only, under its own identity.
  state-publisher:
    <<: *service
    profiles: [robot]
    command: [state_publisher, --period-ms, "40", --secure, /opt/hexapod/certs]
    volumes:
      - ../qos:/opt/hexapod/qos:ro
      - ../config:/opt/hexapod/config:ro
      - ${HEXAPOD_CERTS:-../certs}/state_publisher:/opt/hexapod/certs/state_publisher:ro

  # --- the whole stack with the simulated robot (MuJoCo, real time, 50 Hz) ------------------------
  gateway-sim:
    <<: *service
    profiles: [sim]
    command: [gateway, --backend, sim, --slope-deg, "${HEXAPOD_SLOPE_DEG:-0}"]
  control-sim:
    <<: *service
    profiles: [sim]
    command: [control, --controller, fuzzy]
  state-publisher-sim:
    <<: *service
    profiles: [sim]
    command: [state_publisher]

  # --- optional: a monitor that logs one JSON view of every topic every 5 s -----------------------
  # monitor: of the secured robot (the monitor identity: reads everything, publishes nothing)
  monitor:
    <<: *service
    profiles: [monitor]
    restart: "no"
    command: [monitor, --json, --refresh, "5", --secure, /opt/hexapod/certs]
    volumes:
      - ../qos:/opt/hexapod/qos:ro
      - ../config:/opt/hexapod/config:ro
      - ${HEXAPOD_CERTS:-../certs}/monitor:/opt/hexapod/certs/monitor:ro
  # operator: hexapod_cmd and teleop for the secured robot, e.g.
  #   docker compose -f docker/compose.yaml run --rm operator cmd stand --secure /opt/hexapod/certs
  operator:
    <<: *service
    profiles: [operator]
    restart: "no"
    command: [cmd, --help]
    volumes:
      - ../qos:/opt/hexapod/qos:ro
      - ../config:/opt/hexapod/config:ro
      - ${HEXAPOD_CERTS:-../certs}/operator:/opt/hexapod/certs/operator:ro
  # monitor-sim: of the simulated robot, which runs unsecured
  monitor-sim:
    <<: *service
    profiles: [sim-monitor]
    restart: "no"
    command: [monitor, --json, --refresh, "5"]
