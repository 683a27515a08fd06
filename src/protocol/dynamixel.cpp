#include "hexapod/protocol/dynamixel.hpp"

#include <cstring>

namespace hexapod::dynamixel {

const char* to_string(Instruction i) {
  switch (i) {
    case Instruction::kPing: return "PING";
    case Instruction::kReadData: return "READ_DATA";
    case Instruction::kWriteData: return "WRITE_DATA";
    case Instruction::kRegWrite: return "REG_WRITE";
    case Instruction::kAction: return "ACTION";
    case Instruction::kReset: return "RESET";
    case Instruction::kSyncWrite: return "SYNC_WRITE";
  }
  return "unknown instruction";
}

const char* to_string(ErrorBit b) {
  switch (b) {
    case ErrorBit::kInputVoltage: return "input voltage";
    case ErrorBit::kAngleLimit: return "angle limit";
    case ErrorBit::kOverheating: return "overheating";
    case ErrorBit::kRange: return "range";
    case ErrorBit::kChecksum: return "checksum";
    case ErrorBit::kOverload: return "overload";
    case ErrorBit::kInstruction: return "instruction";
  }
  return "unknown";
}

std::string error_names(std::uint8_t error) {
  if (error == 0) return "none";
  std::string s;
  for (ErrorBit b : kAllErrorBits) {
    if (!has(error, b)) continue;
    if (!s.empty()) s += '|';
    s += to_string(b);
  }
  if ((error & 0x80) != 0) s += s.empty() ? "bit7" : "|bit7";
  return s;
}

std::uint8_t checksum(const std::uint8_t* from_id, std::size_t n) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += from_id[i];
  return static_cast<std::uint8_t>(~sum & 0xFFu);
}

bool build_packet(std::uint8_t id, std::uint8_t code, const std::uint8_t* params,
                  std::size_t n_params, Packet& out) {
  out.size = 0;
  if (n_params > 253 || (n_params > 0 && params == nullptr) || id == 0xFF) return false;
  out.bytes[0] = 0xFF;
  out.bytes[1] = 0xFF;
  out.bytes[2] = id;
  out.bytes[3] = static_cast<std::uint8_t>(n_params + 2);
  out.bytes[4] = code;
  if (n_params > 0) std::memcpy(&out.bytes[5], params, n_params);
  out.bytes[5 + n_params] = checksum(&out.bytes[2], n_params + 3);
  out.size = n_params + 6;
  return true;
}

bool build_ping(std::uint8_t id, Packet& out) {
  return build_packet(id, static_cast<std::uint8_t>(Instruction::kPing), nullptr, 0, out);
}

bool build_read(std::uint8_t id, std::uint8_t address, std::uint8_t length, Packet& out) {
  if (id == kBroadcastId || length == 0) {  // a broadcast read would make every servo answer
    out.size = 0;
    return false;
  }
  const std::uint8_t p[2] = {address, length};
  return build_packet(id, static_cast<std::uint8_t>(Instruction::kReadData), p, 2, out);
}

bool build_write(std::uint8_t id, std::uint8_t address, const std::uint8_t* data,
                 std::size_t n, Packet& out) {
  out.size = 0;
  if (n == 0 || n > 252 || data == nullptr) return false;
  std::array<std::uint8_t, 253> p{};
  p[0] = address;
  std::memcpy(&p[1], data, n);
  return build_packet(id, static_cast<std::uint8_t>(Instruction::kWriteData), p.data(), n + 1,
                      out);
}

bool build_sync_write(std::uint8_t address, std::uint8_t data_length, const std::uint8_t* ids,
                      const std::uint8_t* data, std::size_t count, Packet& out) {
  out.size = 0;
  const std::size_t n_params = 2 + count * (1u + data_length);
  if (count == 0 || data_length == 0 || n_params > 253 || ids == nullptr || data == nullptr)
    return false;
  std::array<std::uint8_t, 253> p{};
  p[0] = address;
  p[1] = data_length;
  std::size_t j = 2;
  for (std::size_t k = 0; k < count; ++k) {
    if (ids[k] > kMaxId) return false;
    p[j++] = ids[k];
    std::memcpy(&p[j], data + k * data_length, data_length);
    j += data_length;
  }
  return build_packet(kBroadcastId, static_cast<std::uint8_t>(Instruction::kSyncWrite),
                      p.data(), n_params, out);
}

bool build_status(std::uint8_t id, std::uint8_t error, const std::uint8_t* params,
                  std::size_t n_params, Packet& out) {
  return build_packet(id, error, params, n_params, out);
}

}  // namespace hexapod::dynamixel
