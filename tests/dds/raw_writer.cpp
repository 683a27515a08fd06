// hexapod_raw_writer: a DDS participant that knows none of the project's types. It registers a
// TopicDataType of its own under each topic's ROS 2 type name and publishes raw payloads: every
// malformed shape a peer of another vintage, a corrupt link or a stranger could send (non-CDR and
// XCDR2 encapsulations, truncation, huge lengths, bool bytes other than 0/1, older and longer
// layouts of a type). Tests start it beside the robot's processes and check that they survive.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "raw_type.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using hexapod::dds::test::Bytes;
using hexapod::dds::test::RawType;

// Little-endian CDR body, aligned from the end of the 4-byte encapsulation header.
struct Cdr {
  Bytes b{0x00, 0x01, 0x00, 0x00};  // CDR_LE
  void align(std::size_t n) {
    while ((b.size() - 4) % n != 0) b.push_back(0);
  }
  template <class T>
  void put(T v) {
    align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  void header() {
    put<std::int32_t>(1);
    put<std::uint32_t>(0);
    str("raw");
  }
};

// GaitCommand as hexapod_msgs 0.3.0 had it (before motion, linear_*, angular_z and gait): a WALK.
Cdr old_gait_command_cdr(std::uint32_t id) {
  Cdr c;
  c.header();
  c.put<std::uint8_t>(1);  // WALK
  c.put<double>(0.04);
  c.put<double>(0.03);
  c.put<double>(1.6);
  c.put<std::uint8_t>(3);
  c.put<std::uint32_t>(id);
  c.put<double>(60.0);
  return c;
}
Bytes old_gait_command() { return old_gait_command_cdr(7).b; }

// Today's GaitCommand (0.5.0), a WALK, with 8 bytes more: a newer, longer layout.
Bytes long_gait_command() {
  Cdr c = old_gait_command_cdr(8);
  c.put<std::uint8_t>(0);  // motion
  for (int i = 0; i < 3; ++i) c.put<double>(0.0);  // linear_x, linear_y, angular_z
  c.put<std::uint8_t>(0);  // gait
  c.put<double>(1.0);      // what no version has
  return c.b;
}

Bytes twist(double v, std::size_t extra) {
  Cdr c;
  for (int i = 0; i < 6; ++i) c.put<double>(v);
  for (std::size_t i = 0; i < extra; ++i) c.b.push_back(0x5a);
  return c.b;
}

// GaitState with a bool byte of 2 (last_command_accepted).
Bytes gait_state_bool2() {
  Cdr c;
  c.header();
  c.put<std::uint8_t>(1);
  c.put<std::uint32_t>(0);
  c.put<std::uint8_t>(0);
  c.put<std::uint8_t>(0);
  c.put<std::uint32_t>(0);
  c.put<std::uint8_t>(2);  // boolean
  c.str("");
  c.put<std::uint8_t>(0);
  c.str("");
  return c.b;
}

struct Shape {
  std::string name;
  Bytes bytes;
};

// Every shape for a topic of `ros_type` ("geometry_msgs/msg/Twist").
std::vector<Shape> shapes_for(const std::string& ros_type, std::mt19937& rng) {
  auto random_bytes = [&](std::size_t n) {
    Bytes b(n);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    return b;
  };
  auto with_header = [](Bytes head, const Bytes& body) {
    head.insert(head.end(), body.begin(), body.end());
    return head;
  };
  const Bytes valid_twist = twist(0.1, 0);
  const Bytes body = ros_type == "geometry_msgs/msg/Twist" ? Bytes(valid_twist.begin() + 4, valid_twist.end()) : Bytes();
  std::vector<Shape> s = {
      {"not_cdr", with_header({0xde, 0xad, 0xbe, 0xef}, random_bytes(32))},
      {"unknown_encapsulation", with_header({0x00, 0x42, 0x00, 0x00}, random_bytes(32))},
      {"xcdr2_plain", with_header({0x00, 0x11, 0x00, 0x00}, body.empty() ? random_bytes(48) : body)},
      {"xcdr2_delimited", with_header({0x00, 0x15, 0x00, 0x00}, random_bytes(48))},
      {"pl_cdr", with_header({0x00, 0x03, 0x00, 0x00}, random_bytes(48))},
      {"two_bytes", {0x00, 0x01}},
      {"header_only", {0x00, 0x01, 0x00, 0x00}},
      {"huge_lengths", with_header({0x00, 0x01, 0x00, 0x00}, Bytes(64, 0xff))},
      {"garbage", with_header({0x00, 0x01, 0x00, 0x00}, random_bytes(256))},
      {"garbage_be", with_header({0x00, 0x00, 0x00, 0x00}, random_bytes(256))},
      {"bool_bytes", with_header({0x00, 0x01, 0x00, 0x00}, Bytes(64, 0x02))},
  };
  if (ros_type == "geometry_msgs/msg/Twist") {
    s.push_back({"truncated", Bytes(valid_twist.begin(), valid_twist.begin() + 28)});
    s.push_back({"longer_layout", twist(0.1, 8)});
  }
  if (ros_type == "hexapod_msgs/msg/GaitCommand") {
    s.push_back({"older_layout", old_gait_command()});
    s.push_back({"longer_layout", long_gait_command()});
  }
  if (ros_type == "hexapod_msgs/msg/GaitState") s.push_back({"bool_2", gait_state_bool2()});
  return s;
}

struct TopicSpec {
  const char* ros_name;  // relative names are put under the namespace
  const char* ros_type;  // "pkg/msg/X"
};

const TopicSpec kTopics[] = {
    {"joint_states", "sensor_msgs/msg/JointState"},       {"imu", "sensor_msgs/msg/Imu"},
    {"joint_commands", "hexapod_msgs/msg/JointCommand"},  {"stability", "hexapod_msgs/msg/StabilityState"},
    {"gait_command", "hexapod_msgs/msg/GaitCommand"},     {"gait_state", "hexapod_msgs/msg/GaitState"},
    {"sim_truth", "hexapod_msgs/msg/SimTruth"},           {"/diagnostics", "diagnostic_msgs/msg/DiagnosticArray"},
    {"cmd_vel", "geometry_msgs/msg/Twist"},               {"robot_description", "std_msgs/msg/String"},
    {"/tf", "tf2_msgs/msg/TFMessage"},                    {"/tf_static", "tf2_msgs/msg/TFMessage"},
    {"stability_markers", "visualization_msgs/msg/MarkerArray"}, {"gateway_status", "hexapod_msgs/msg/GatewayStatus"},
};

// ROS 2 on DDS: pkg/msg/X is pkg::msg::dds_::X_, /a/b is rt/a/b.
std::string dds_type(const std::string& ros_type) {
  const auto a = ros_type.find('/'), b = ros_type.rfind('/');
  return ros_type.substr(0, a) + "::msg::dds_::" + ros_type.substr(b + 1) + "_";
}
std::string dds_topic(const std::string& ns, const std::string& name) {
  return name.front() == '/' ? "rt" + name : "rt/" + ns + "/" + name;
}

struct Endpoint {
  std::string topic;
  std::vector<Shape> shapes;
  fdds::DataWriter* writer = nullptr;
  std::uint64_t sent = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hexapod_raw_writer: publishes malformed raw payloads on a robot's topics under their ROS 2 type "
               "names, with a TopicDataType of its own (test tool). Writers are reliable and transient-local with a "
               "2 ms offered deadline, so that every reader of the robot matches them."};
  std::string qos_file, profile = "hexapod_participant_loopback", ns = "hexapod";
  std::vector<std::string> only;
  double seconds = 3.0, rate = 100.0, wait_s = 10.0;
  app.add_option("--qos", qos_file, "Fast DDS XML profile file with the participant profile")->required();
  app.add_option("--profile", profile, "Participant profile in the file")->capture_default_str();
  app.add_option("--namespace", ns, "Robot namespace")->capture_default_str();
  app.add_option("--topics", only, "ROS names of the topics to write (default: every topic of a robot)");
  app.add_option("--seconds", seconds, "How long to publish, s")->capture_default_str()->check(CLI::Range(0.1, 600.0));
  app.add_option("--rate", rate, "Samples per second on each topic")->capture_default_str()->check(CLI::Range(1.0, 5000.0));
  app.add_option("--wait", wait_s, "Wait up to S seconds for each writer to match a reader first")->capture_default_str();
  app.footer("Environment: ROS_DOMAIN_ID (default 0). Prints one JSON line with the samples sent per topic. "
             "Exit codes: 0 done, 2 DDS set-up failed, 4 a topic matched no reader within --wait, 64 bad command line.");
  CLI11_PARSE(app, argc, argv);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos_file) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "hexapod_raw_writer: cannot load %s\n", qos_file.c_str());
    return 2;
  }
  const char* domain_env = std::getenv("ROS_DOMAIN_ID");
  const auto domain = static_cast<fdds::DomainId_t>(domain_env != nullptr ? std::atoi(domain_env) : 0);
  fdds::DomainParticipant* participant = factory->create_participant_with_profile(domain, profile);
  if (participant == nullptr) {
    std::fprintf(stderr, "hexapod_raw_writer: no participant with profile %s\n", profile.c_str());
    return 2;
  }
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 16;
  wq.deadline().period = eprosima::fastrtps::Duration_t(0, 2'000'000);
  wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;

  std::mt19937 rng(12345);
  std::vector<Endpoint> endpoints;
  for (const auto& t : kTopics) {
    if (!only.empty() && std::find(only.begin(), only.end(), t.ros_name) == only.end()) continue;
    Endpoint e;
    e.topic = dds_topic(ns, t.ros_name);
    e.shapes = shapes_for(t.ros_type, rng);
    fdds::TypeSupport type(new RawType(dds_type(t.ros_type)));
    type.register_type(participant);
    fdds::Topic* topic = participant->create_topic(e.topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    e.writer = topic != nullptr ? publisher->create_datawriter(topic, wq) : nullptr;
    if (e.writer == nullptr) {
      std::fprintf(stderr, "hexapod_raw_writer: no writer for %s\n", e.topic.c_str());
      return 2;
    }
    endpoints.push_back(std::move(e));
  }
  int rc = 0;
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  for (auto& e : endpoints) {
    fdds::PublicationMatchedStatus st;
    while (e.writer->get_publication_matched_status(st) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
           st.current_count == 0 && std::chrono::steady_clock::now() < wait_end)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (st.current_count == 0) {
      std::fprintf(stderr, "hexapod_raw_writer: %s matched no reader within %.1f s\n", e.topic.c_str(), wait_s);
      rc = 4;
    }
  }
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0;
  for (std::size_t i = 0; std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds); ++i) {
    for (auto& e : endpoints) {
      Bytes b = e.shapes[i % e.shapes.size()].bytes;
      if (e.writer->write(&b)) ++e.sent;
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::string json = "{\"sent\":{";
  for (std::size_t i = 0; i < endpoints.size(); ++i)
    json += (i ? "," : "") + std::string("\"") + endpoints[i].topic + "\":" + std::to_string(endpoints[i].sent);
  json += "}}";
  std::printf("%s\n", json.c_str());
  std::fflush(stdout);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return rc;
}
