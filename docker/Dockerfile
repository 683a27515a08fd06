# hexapod-dds services for the robot's board: one image, the service picked by the command.
#   docker build -f docker/Dockerfile -t hexapod-dds .        (from the repository root)
#   docker run --rm --network host --ipc host hexapod-dds gateway --backend sim
# Stage "build" installs the -dev packages, builds the four executables and runs the pure unit
# tests; the runtime stage has only runtime libraries, the executables, qos/ and config/.

FROM debian:bookworm-slim AS build
ARG DEBIAN_FRONTEND=noninteractive
# The one package list, up to its image marker (the rest is for the full test suite and fuzzing).
# man1 must exist for the JRE of fastddsgen to configure: slim images drop /usr/share/man.
COPY scripts/debian-packages.txt /tmp/
RUN sed '/^# ---- end of the image build stage/q' /tmp/debian-packages.txt \
      | grep -v -e '^#' -e '^[[:space:]]*$' > /tmp/build-packages \
 && mkdir -p /usr/share/man/man1 \
 && apt-get update \
 && xargs -a /tmp/build-packages apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
# Sources at /opt/hexapod, where the runtime stage puts qos/ and config/ (HEXAPOD_DATA_DIR below
# points the tools' default paths there).
WORKDIR /opt/hexapod
COPY . .
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" \
      -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" -DHEXAPOD_WERROR=ON -DHEXAPOD_BUILD_BENCH=OFF \
      -DHEXAPOD_UNIT_TESTS_ONLY=ON \
 && cmake --build build -j"$(nproc)" --target hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor \
      hexapod_state_publisher \
      test_core test_fuzzy test_hw test_supervisor hexapod_servo_tests \
 && ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 300 \
 && strip build/src/apps/hexapod_gateway build/src/apps/hexapod_control build/src/apps/hexapod_cmd \
      build/src/apps/hexapod_monitor build/src/apps/hexapod_state_publisher

FROM debian:bookworm-slim
ARG DEBIAN_FRONTEND=noninteractive
COPY scripts/debian-runtime-packages.txt /tmp/
RUN apt-get update \
 && grep -v -e '^#' -e '^[[:space:]]*$' /tmp/debian-runtime-packages.txt \
      | xargs apt-get install -y --no-install-recommends \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /tmp/debian-runtime-packages.txt
# Non-root; dialout owns the serial devices (/dev/ttyUSB0 servo bus, /dev/ttyACM0 IMU).
RUN useradd --system --uid 10001 --user-group --groups dialout --no-create-home \
      --home-dir /opt/hexapod --shell /usr/sbin/nologin hexapod
COPY --from=build /opt/hexapod/build/src/apps/hexapod_gateway /opt/hexapod/build/src/apps/hexapod_control \
     /opt/hexapod/build/src/apps/hexapod_cmd /opt/hexapod/build/src/apps/hexapod_monitor \
     /opt/hexapod/build/src/apps/hexapod_state_publisher /usr/local/bin/
COPY qos/ /opt/hexapod/qos/
COPY config/ /opt/hexapod/config/
COPY docker/entrypoint.sh /usr/local/bin/hexapod-entrypoint
COPY docker/healthcheck.sh /usr/local/bin/hexapod-healthcheck
ENV ROS_DOMAIN_ID=0 \
    HEXAPOD_DATA_DIR=/opt/hexapod \
    HEXAPOD_NAMESPACE=hexapod \
    HEXAPOD_QOS_FILE=/opt/hexapod/qos/hexapod_qos.xml \
    HEXAPOD_PROFILE=hexapod_participant \
    HEXAPOD_ROBOT_FILE=/opt/hexapod/config/robot.yaml \
    HEXAPOD_FUZZY_FILE=/opt/hexapod/config/fuzzy_pd.fll
WORKDIR /opt/hexapod
USER hexapod
# What it checks: docker/healthcheck.sh (the service's own topic seen by a short monitor).
HEALTHCHECK --interval=30s --timeout=15s --start-period=20s --retries=3 CMD ["hexapod-healthcheck"]
ENTRYPOINT ["hexapod-entrypoint"]
CMD ["gateway", "--backend", "sim"]
