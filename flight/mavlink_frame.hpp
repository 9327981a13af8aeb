// MAVLink 2 framing, written by hand (Debian ships no MAVLink C library): a payload built
// little-endian field by field, and the unsigned frame around it with its X.25 checksum
// (https://mavlink.io/en/guide/serialization.html).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace omnitraj {

// CRC-16/MCRF4XX, which MAVLink calls X.25: polynomial 0x1021 reflected, initial 0xFFFF, no
// final xor. `crc` carries a running checksum over several calls.
std::uint16_t mavlink_crc(std::string_view bytes, std::uint16_t crc = 0xFFFF);

// A message's payload in wire order. MAVLink sorts a message's fields by the size of their
// type, largest first and otherwise as declared, and puts the extension fields after them, as
// declared; the caller appends the fields in that order.
class MavlinkPayload {
 public:
  // Rounded to the nearest float; std::invalid_argument beyond the range of a float.
  MavlinkPayload& f32(double value);
  MavlinkPayload& u32(std::uint32_t value);
  MavlinkPayload& u16(std::uint16_t value);
  MavlinkPayload& u8(std::uint8_t value);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

struct MavlinkSender {
  std::uint8_t system_id = 0, component_id = 0;
};

// Appends one unsigned MAVLink 2 frame to `out`: 0xFD, the payload's length after the trailing
// zero bytes are cut (at least one byte is kept), incompat and compat flags 0, `sequence`, the
// sender's ids, the 24-bit message id, the payload and the checksum over everything after the
// 0xFD followed by the message's CRC_EXTRA, little-endian. std::invalid_argument when the
// payload is empty or longer than 255 bytes, or the id does not fit 24 bits.
void append_mavlink2_frame(std::string& out, const MavlinkSender& sender, std::uint8_t sequence,
                           std::uint32_t message_id, std::uint8_t crc_extra,
                           const MavlinkPayload& payload);

}  // namespace omnitraj
