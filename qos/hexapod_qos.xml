<?xml version="1.0" encoding="UTF-8"?>
<!--
  hexapod-dds QoS profiles (Fast DDS 2.9 XML), picked by name in code (hexapod/dds/profiles.hpp).
  Code never re-sets a field set here, with one exception: hexapod::dds::Context multiplies every
  <deadline><period> by its deadline scale (the services' deadline-scale option, default 1).

  Loop period T = 20 ms (50 Hz), from the RX bus budget: the gateway reads the 18 RX servos one by
  one each cycle. A READ of 6 bytes is about 16 bytes on the wire both ways (0.16 ms at 1 Mbps),
  plus the servo's return delay and the USB-serial adapter's latency: 0.5 to 1 ms per transaction,
  so 9 to 18 ms per cycle for reads, plus one SYNC_WRITE of all goal positions (< 1 ms). 20 ms is
  the shortest period with margin at the worst case; faster loops (sim, loopback) scale the
  deadlines with the deadline-scale option (0.1 gives a 2 ms period for 500 Hz).

  Deadlines are multiples of T: a writer offers 2 T (its own loop may miss one cycle without a
  report), a reader requests 3 T (two consecutive samples lost or late before it reports), and
  offered <= requested as DDS requires for a match. A dead publisher is reported within
  3 T + one period of the reader's deadline timer.

  Every policy is explicit: Fast DDS's compiled-in defaults are not ROS 2's (a default writer is
  RELIABLE + TRANSIENT_LOCAL, a default reader BEST_EFFORT + VOLATILE). Pitfalls (PLATFORM.md):
  <historyQos> belongs under <topic>, and one wrong element makes the whole file fail to load.
  Data-sharing is off: our types have unbounded sequences, so they could not use it anyway.
  Resource limits are left unlimited (Fast DDS and ROS 2 agree on that default), except for the
  KEEP_ALL endpoints (gait commands, the stability recorder), which are bounded.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hexapod_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hexapod_shm</transport_id>
        <type>SHM</type>
        <!-- A first open of a peer's port may sleep a third of this on the discovery thread
             (SharedMemGlobal::open_port_internal): 333 ms at the default 1 s, 100 ms here, so a
             newcomer's first sample comes within 0.5 s (docs/topics-and-qos.md). -->
        <healthy_check_timeout_ms>300</healthy_check_timeout_ms>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hexapod_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <!-- Across machines (docs/interop.md): UDP through one whitelisted interface plus loopback. Site values: the example network 10.200.0.0/24 of
           docs/interop.md and tests/interop/test_network.cpp, robot 10.200.0.1, monitor 10.200.0.2;
           edit the addresses for yours. -->
      <transport_descriptor>
        <transport_id>hexapod_udpv4_robot_net</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.200.0.1</address>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hexapod_udpv4_monitor_net</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.200.0.2</address>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default: UDPv4 only, same host included. Shared memory is opt-in (hexapod_participant_shm):
         with Fast DDS 2.9.1, a service restarted after kill -9 took 1.4-3.4 s to get its peer's data
         over SHM (0.4 s over UDP), and twice in about 55 restarts never got it again
         (docs/reliability-faults.md). A robot's services must come back after a crash. -->
    <!-- Every participant announces itself every 250 ms (Fast DDS: 3 s). A newcomer misses the
         robot's answer to its first announcement: Fast DDS 2.9 announces before it registers its
         receivers, and a known participant's later announcements get no answer. It then waits
         for the robot's next periodic announcement: up to 3 s before, 0.25 s now (measured:
         bench/dds/run_first_sample_bench.sh, docs/topics-and-qos.md#participant-profiles). The
         cost: simple discovery's steady traffic is P^2 / 0.25 s datagrams instead of P^2 / 3 s,
         12x; for large fleets use a discovery server (docs/scale.md). -->
    <participant profile_name="hexapod_participant" is_default_profile="true">
      <rtps>
        <name>hexapod</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- UDPv4 and shared memory (same host): less copying for large samples, at the restart cost
         above. For containers, it needs host IPC. -->
    <participant profile_name="hexapod_participant_shm">
      <rtps>
        <name>hexapod_shm</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4</transport_id>
          <transport_id>hexapod_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- UDP on 127.0.0.1 only, no SHM: tests (no /dev/shm leftovers, no traffic off the host) and
         interoperability with a Cyclone participant restricted to loopback (PLATFORM.md).
         No initial peers, on purpose: participants announce themselves (SPDP) to the domain's
         multicast group 239.255.0.1:7400+250*domain through 127.0.0.1 (on lo, which works here
         although lo has no MULTICAST flag), so any number of participants find each other
         (docs/scale.md). An initial peer list replaces that group: with 127.0.0.1 as the only peer,
         Fast DDS announced only to the ports of participant ids 0-3 (maxInitialPeersRange 4), and
         participants started 5th and later (id >= 4) never found each other. -->
    <participant profile_name="hexapod_participant_loopback">
      <rtps>
        <name>hexapod_loopback</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- As hexapod_participant_loopback plus shared memory, hexapod_participant_shm's same-host
         path without traffic off the host (discovery by multicast on lo, as there): the kill -9
         test (tests/system/test_kill_storm.cpp) checks that killed services leave no /dev/shm
         files behind. Use it for every participant: one on hexapod_participant_loopback (UDP
         only) discovered only some of them. -->
    <participant profile_name="hexapod_participant_loopback_shm">
      <rtps>
        <name>hexapod_loopback_shm</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4_loopback</transport_id>
          <transport_id>hexapod_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- joint_states, imu, sim_truth: gateway -> control, one sample per loop period. Offered deadline
         2 periods. Reliable, as REP-2003 asks of sensor drivers: every reader then matches, a ROS 2
         node with the default (reliable) QoS too, while the consumers here read best effort, and
         keep last 1 never blocks a write. Measured (bench/dds/run_qos_bench.sh build 5 20, 500 Hz,
         two monitors, 5 interleaved rounds): loop p50 1.07x the best-effort writers' (95 % CI 0.99 to
         1.15) with best-effort readers; 1.44x (1.14 to 1.74) while two readers subscribe reliable. -->
    <data_writer profile_name="sensor_stream_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>40000000</nanosec></period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="sensor_stream_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>60000000</nanosec></period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- cmd_vel (geometry_msgs/Twist) -> control: best effort, volatile, keep last 1, no deadline, so
         any Twist publisher matches (teleop_twist_keyboard and Nav2 publish reliable, volatile). The
         control service's timeout is the walk lease each Twist renews (0.5 s), not a deadline. -->
    <data_reader profile_name="cmd_vel_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- hexapod_record's reader of the best-effort streams (joint_states, imu, joint_commands,
         sim_truth): deep enough that no sample is dropped between two listener calls, no deadline. -->
    <data_reader profile_name="stream_record_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- joint_commands: control -> gateway, one per received joint state. Offered deadline 2 periods. -->
    <data_writer profile_name="command_stream_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>40000000</nanosec></period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- Depth 4: a command that arrives while the gateway is late stays until taken, so the
         gateway can tell superseded commands (received, a newer one came) from lost ones. -->
    <data_reader profile_name="command_stream_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>60000000</nanosec></period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- gait_command: operator -> control, sporadic. A late joiner gets the last command. -->
    <data_writer profile_name="gait_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- gait_command from a tool that must not lose a command of a burst (tests/reliability:
         hexapod_storm): KEEP_ALL, at most 64 unacknowledged; write() blocks up to
         max_blocking_time when the control service falls behind, and fails after it. 64, not more:
         256 small datagrams in flight overflowed the reader's default UDP receive buffer (212 kB),
         and the joint states that share its socket were lost with them. -->
    <data_writer profile_name="gait_command_queue_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>32</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- KEEP_ALL, bounded: every command that arrives is processed, in order, and none is
         overwritten by the next one (a command storm is answered command by command). When 256
         wait unprocessed, the reader accepts no more and the writer resends them later (reliable
         flow control), so memory stays bounded whatever a writer does. -->
    <data_reader profile_name="gait_command_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>32</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- stability (every period), gait_state (on change, >= 1 Hz): control -> monitors. -->
    <data_writer profile_name="state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- stability: control -> monitors and recorders, every period. As state_writer, but the
         writer keeps the last 50 samples (1 s at 50 Hz): a reliable reader that lost a packet gets
         it resent for that long (repairs take a heartbeat period, 100 ms), and a recorder that
         joins within 1 s of the start gets the whole run. Never blocks the control loop. -->
    <data_writer profile_name="stability_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- hexapod_monitor with a recording file: every stability sample, none overwritten (KEEP_ALL). At most
         1000 (20 s at 50 Hz) wait to be written; beyond that the reader refuses samples, the
         writer resends from its last 50, and what it no longer holds is counted as lost. -->
    <data_reader profile_name="stability_record_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- hexapod_record on /tf and stability_markers, whose writers are volatile (tf2's and RViz's
         convention): as stability_record_reader, but volatile, which a volatile writer matches. -->
    <data_reader profile_name="volatile_record_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- /diagnostics: services -> monitors, about 1 Hz. -->
    <data_writer profile_name="diagnostics_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- /diagnostics is shared by every robot on the domain and keyless (one instance): a depth of 1
         would let one robot's array overwrite another's before the reader takes it. 16 arrays:
         about one second of 16 gateways. -->
    <data_reader profile_name="diagnostics_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- hexapod_state_publisher: robot_description and /tf_static, written once. As ROS 2's
         robot_state_publisher and tf2's static broadcaster: reliable, transient local, keep last 1,
         so an RViz or tf2 listener that starts later gets them at once. -->
    <data_writer profile_name="latched_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- /tf: every joint state (50 Hz). tf2's dynamic broadcaster QoS: reliable, volatile, keep last
         100; keep last, so a slow listener never blocks the writer (it loses the oldest). -->
    <data_writer profile_name="tf_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- stability_markers: every stability sample. Reliable, volatile, keep last 1: RViz's Marker
         display subscribes reliable by default, and only the newest picture matters. -->
    <data_writer profile_name="markers_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period>DURATION_INFINITY</period></deadline>
        <latencyBudget><duration><sec>0</sec><nanosec>0</nanosec></duration></latencyBudget>
        <lifespan><duration>DURATION_INFINITY</duration></lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration>DURATION_INFINITY</lease_duration>
        </liveliness>
        <ownership><kind>SHARED</kind></ownership>
        <data_sharing><kind>OFF</kind></data_sharing>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- The same as hexapod_participant_loopback, kept by name for its users (tests/interop,
         scripts/record_walk.sh, bench/dds/run_qos_bench.sh). It used to raise maxInitialPeersRange
         to 32 to work around the initial peer limit that hexapod_participant_loopback no longer has. -->
    <participant profile_name="hexapod_participant_loopback_many">
      <rtps>
        <name>hexapod_loopback_many</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- The robot's services (gateway, control) on the robot's computer. -->
    <participant profile_name="hexapod_participant_robot_net">
      <rtps>
        <name>hexapod_robot_net</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4_robot_net</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- hexapod_monitor, hexapod_cmd on the monitoring machine. -->
    <participant profile_name="hexapod_participant_monitor_net">
      <rtps>
        <name>hexapod_monitor_net</name>
        <builtin>
          <discovery_config>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>hexapod_udpv4_monitor_net</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
