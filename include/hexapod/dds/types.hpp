// The generated C++ types of every topic, and the map from a type to its type support: the
// fastddsgen PubSubType behind Checked<> (a deserialize no payload can crash), used by Context to
// register types and by the record tools. Types are registered under the ROS 2 names
// pkg::msg::dds_::X_ (fastddsgen -typeros2).
#pragma once

#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "diagnostic_msgs/msg/DiagnosticStatusPubSubTypes.h"
#include "diagnostic_msgs/msg/KeyValuePubSubTypes.h"
#include "geometry_msgs/msg/Point32PubSubTypes.h"
#include "geometry_msgs/msg/PointPubSubTypes.h"
#include "geometry_msgs/msg/PolygonPubSubTypes.h"
#include "geometry_msgs/msg/QuaternionPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "geometry_msgs/msg/Vector3PubSubTypes.h"
#include "hexapod_msgs/msg/GaitCommandPubSubTypes.h"
#include "hexapod_msgs/msg/GaitStatePubSubTypes.h"
#include "hexapod_msgs/msg/GatewayStatusPubSubTypes.h"
#include "hexapod_msgs/msg/SimTruthPubSubTypes.h"
#include "hexapod_msgs/msg/JointCommandPubSubTypes.h"
#include "hexapod_msgs/msg/StabilityStatePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/HeaderPubSubTypes.h"
#include "std_msgs/msg/StringPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

#include "hexapod/dds/checked_type.hpp"

namespace hexapod::dds {

// PubSubTypeOf<T>::type is the TopicDataType of T. Undefined for types not listed here.
// PubSubTypeOf<T>::generated is fastddsgen's own, whose deserialize throws: never register it.
template <class T>
struct PubSubTypeOf;

#define HEXAPOD_DDS_PUBSUB(ns, X)     \
  template <>                         \
  struct PubSubTypeOf<ns::X> {        \
    using generated = ns::X##PubSubType; \
    using type = Checked<generated, ns::X>; \
  };
HEXAPOD_DDS_PUBSUB(builtin_interfaces::msg, Time)
HEXAPOD_DDS_PUBSUB(std_msgs::msg, Header)
HEXAPOD_DDS_PUBSUB(geometry_msgs::msg, Point)
HEXAPOD_DDS_PUBSUB(geometry_msgs::msg, Point32)
HEXAPOD_DDS_PUBSUB(geometry_msgs::msg, Polygon)
HEXAPOD_DDS_PUBSUB(geometry_msgs::msg, Quaternion)
HEXAPOD_DDS_PUBSUB(geometry_msgs::msg, Vector3)
HEXAPOD_DDS_PUBSUB(sensor_msgs::msg, JointState)
HEXAPOD_DDS_PUBSUB(sensor_msgs::msg, Imu)
HEXAPOD_DDS_PUBSUB(diagnostic_msgs::msg, KeyValue)
HEXAPOD_DDS_PUBSUB(diagnostic_msgs::msg, DiagnosticStatus)
HEXAPOD_DDS_PUBSUB(diagnostic_msgs::msg, DiagnosticArray)
HEXAPOD_DDS_PUBSUB(hexapod_msgs::msg, JointCommand)
HEXAPOD_DDS_PUBSUB(hexapod_msgs::msg, StabilityState)
HEXAPOD_DDS_PUBSUB(hexapod_msgs::msg, GaitCommand)
HEXAPOD_DDS_PUBSUB(hexapod_msgs::msg, GaitState)
HEXAPOD_DDS_PUBSUB(hexapod_msgs::msg, SimTruth)
HEXAPOD_DDS_PUBSUB(hexapod_msgs::msg, GatewayStatus)
HEXAPOD_DDS_PUBSUB(std_msgs::msg, String)
HEXAPOD_DDS_PUBSUB(geometry_msgs::msg, Twist)
HEXAPOD_DDS_PUBSUB(tf2_msgs::msg, TFMessage)
HEXAPOD_DDS_PUBSUB(visualization_msgs::msg, MarkerArray)
#undef HEXAPOD_DDS_PUBSUB

}  // namespace hexapod::dds
