#include "flight/mavlink_frame.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace omnitraj {

std::uint16_t mavlink_crc(std::string_view bytes, std::uint16_t crc) {
  for (const char c : bytes) {
    // MAVLink's crc_accumulate: fold the byte into the low half, then spread it.
    std::uint8_t t = static_cast<std::uint8_t>(c) ^ static_cast<std::uint8_t>(crc & 0xFF);
    t = static_cast<std::uint8_t>(t ^ (t << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
  }
  return crc;
}

MavlinkPayload& MavlinkPayload::f32(double value) {
  if (std::abs(value) > std::numeric_limits<float>::max() && std::isfinite(value))
    throw std::invalid_argument("a value beyond the range of a float32 cannot be sent");
  const float f = static_cast<float>(value);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);  // the IEEE 754 bits (std::bit_cast is C++20)
  return u32(bits);
}

MavlinkPayload& MavlinkPayload::u32(std::uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8)
    bytes_.push_back(static_cast<char>((value >> shift) & 0xFF));
  return *this;
}

MavlinkPayload& MavlinkPayload::u16(std::uint16_t value) {
  bytes_.push_back(static_cast<char>(value & 0xFF));
  bytes_.push_back(static_cast<char>(value >> 8));
  return *this;
}

MavlinkPayload& MavlinkPayload::u8(std::uint8_t value) {
  bytes_.push_back(static_cast<char>(value));
  return *this;
}

void append_mavlink2_frame(std::string& out, const MavlinkSender& sender, std::uint8_t sequence,
                           std::uint32_t message_id, std::uint8_t crc_extra,
                           const MavlinkPayload& payload) {
  const std::string& p = payload.bytes();
  if (p.empty() || p.size() > 255)
    throw std::invalid_argument("a MAVLink 2 payload holds 1 to 255 bytes");
  if (message_id > 0xFFFFFF) throw std::invalid_argument("a MAVLink 2 message id has 24 bits");
  std::size_t length = p.size();
  while (length > 1 && p[length - 1] == '\0') --length;  // MAVLink 2 truncation

  const std::size_t start = out.size();
  out.push_back(static_cast<char>(0xFD));
  out.push_back(static_cast<char>(length));
  out.push_back('\0');  // incompatibility flags: unsigned
  out.push_back('\0');  // compatibility flags
  out.push_back(static_cast<char>(sequence));
  out.push_back(static_cast<char>(sender.system_id));
  out.push_back(static_cast<char>(sender.component_id));
  for (int shift = 0; shift < 24; shift += 8)
    out.push_back(static_cast<char>((message_id >> shift) & 0xFF));
  out.append(p, 0, length);

  std::uint16_t crc = mavlink_crc(std::string_view(out).substr(start + 1));
  const char extra = static_cast<char>(crc_extra);
  crc = mavlink_crc(std::string_view(&extra, 1), crc);
  out.push_back(static_cast<char>(crc & 0xFF));
  out.push_back(static_cast<char>(crc >> 8));
}

}  // namespace omnitraj
