// CAN frames from fuzz input: records of 13 bytes, can_id (4 bytes, little-endian, flags included as the
// kernel gives them), can_dlc (1 byte, any value: a wire struct may carry a DLC over 8) and 8 data bytes.  A
// short tail is ignored.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <cstring>

namespace cheetah::fuzz {

constexpr size_t kCanRecordBytes = 13;

inline size_t can_record_count(size_t size) { return size / kCanRecordBytes; }

inline struct can_frame can_record(const uint8_t* data, size_t k) {
  const uint8_t* r = data + k * kCanRecordBytes;
  struct can_frame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = static_cast<canid_t>(r[0]) | static_cast<canid_t>(r[1]) << 8 | static_cast<canid_t>(r[2]) << 16 |
             static_cast<canid_t>(r[3]) << 24;
  f.can_dlc = r[4];
  std::memcpy(f.data, r + 5, 8);
  return f;
}

}  // namespace cheetah::fuzz
