// A TopicDataType that knows no type: its samples are the payload's bytes, encapsulation header
// included, written as they are. Registered under a topic's ROS 2 type name it matches the
// robot's readers, so a test can send them what no generated type would serialise.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace hexapod::dds::test {

using Bytes = std::vector<std::uint8_t>;

class RawType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 1024;  // a hint for the writer's pool; larger payloads reallocate
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* b = static_cast<const Bytes*>(data);
    if (b->size() > payload->max_size) return false;
    if (!b->empty()) std::memcpy(payload->data, b->data(), b->size());
    payload->length = static_cast<std::uint32_t>(b->size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<const Bytes*>(data)->size()); };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace hexapod::dds::test
