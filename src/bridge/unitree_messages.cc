#include "unitree_messages.h"

#include <cstring>

namespace wbmppi {

namespace {

// Writes fields at their natural alignment into a zeroed buffer.
class Layout {
 public:
  Layout(std::uint8_t* out, std::size_t size) : out_(out), size_(size) {
    std::memset(out, 0, size);
  }
  template <class T>
  void Put(const T& v) {
    Align(alignof(T));
    if (at_ + sizeof(T) > size_) return;  // cannot happen for the fixed layouts below
    std::memcpy(out_ + at_, &v, sizeof(T));
    at_ += sizeof(T);
  }
  template <class T, std::size_t N>
  void Put(const T (&a)[N]) {
    for (const T& v : a) Put(v);
  }
  void Align(std::size_t a) { at_ = (at_ + a - 1) / a * a; }

 private:
  std::uint8_t* out_;
  std::size_t size_;
  std::size_t at_ = 0;
};

template <std::size_t N>
std::uint32_t CrcOf(const std::uint8_t (&bytes)[N]) {
  static_assert(N % 4 == 0);
  std::uint32_t words[N / 4];
  for (std::size_t i = 0; i < N / 4; ++i)
    words[i] = std::uint32_t(bytes[4 * i]) | std::uint32_t(bytes[4 * i + 1]) << 8 |
               std::uint32_t(bytes[4 * i + 2]) << 16 | std::uint32_t(bytes[4 * i + 3]) << 24;
  return UnitreeCrc32(words, N / 4 - 1);
}

}  // namespace

std::uint32_t UnitreeCrc32(const std::uint32_t* words, std::size_t count) {
  constexpr std::uint32_t kPolynomial = 0x04C11DB7;
  std::uint32_t crc = 0xFFFFFFFF;
  for (std::size_t i = 0; i < count; ++i) {
    for (int bit = 31; bit >= 0; --bit) {
      const bool top = (crc >> 31) != ((words[i] >> bit) & 1u);
      crc <<= 1;
      if (top) crc ^= kPolynomial;
    }
  }
  return crc;
}

void LayOut(const unitree_go_msg_dds__LowCmd_& m, std::uint8_t (&out)[kGoLowCmdBytes]) {
  Layout l(out, kGoLowCmdBytes);
  l.Put(m.head);
  l.Put(m.level_flag);
  l.Put(m.frame_reserve);
  l.Put(m.sn);
  l.Put(m.version);
  l.Put(m.bandwidth);
  for (const auto& c : m.motor_cmd) {
    l.Align(4);  // MotorCmd_'s alignment: its widest member
    l.Put(c.mode);
    l.Put(c.q);
    l.Put(c.dq);
    l.Put(c.tau);
    l.Put(c.kp);
    l.Put(c.kd);
    l.Put(c.reserve);
  }
  l.Put(m.bms_cmd.off);  // BmsCmd_: bytes only
  l.Put(m.bms_cmd.reserve);
  l.Put(m.wireless_remote);
  l.Put(m.led);
  l.Put(m.fan);
  l.Put(m.gpio);
  l.Put(m.reserve);
  l.Put(m.crc);
}

void LayOut(const unitree_hg_msg_dds__LowCmd_& m, std::uint8_t (&out)[kHgLowCmdBytes]) {
  Layout l(out, kHgLowCmdBytes);
  l.Put(m.mode_pr);
  l.Put(m.mode_machine);
  for (const auto& c : m.motor_cmd) {
    l.Align(4);
    l.Put(c.mode);
    l.Put(c.q);
    l.Put(c.dq);
    l.Put(c.tau);
    l.Put(c.kp);
    l.Put(c.kd);
    l.Put(c.reserve);
  }
  l.Put(m.reserve);
  l.Put(m.crc);
}

std::uint32_t CommandCrc(const unitree_go_msg_dds__LowCmd_& m) {
  std::uint8_t bytes[kGoLowCmdBytes];
  LayOut(m, bytes);
  return CrcOf(bytes);
}

std::uint32_t CommandCrc(const unitree_hg_msg_dds__LowCmd_& m) {
  std::uint8_t bytes[kHgLowCmdBytes];
  LayOut(m, bytes);
  return CrcOf(bytes);
}

}  // namespace wbmppi
