#pragma once
// ByteWriter: appends little-endian fields to a byte buffer. The buffer is
// the caller's, so a connection reuses one allocation for every frame.
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace strider::protocol {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(v); }
  void boolean(bool v) { out_.push_back(v ? 1 : 0); }
  void u16(std::uint16_t v) { le<2>(v); }
  void u32(std::uint32_t v) { le<4>(v); }
  void u64(std::uint64_t v) { le<8>(v); }
  void f64(double v) { le<8>(std::bit_cast<std::uint64_t>(v)); }  // IEEE 754 binary64 bits
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  // u32 byte length, then the bytes (no terminator).
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
    out_.insert(out_.end(), p, p + s.size());
  }
  // u32 count, then the values.
  void f64_array(std::span<const double> values) {
    u32(static_cast<std::uint32_t>(values.size()));
    if (values.empty()) return;
    if constexpr (std::endian::native == std::endian::little) {
      const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
      out_.insert(out_.end(), p, p + values.size_bytes());
    } else {
      for (double v : values) f64(v);
    }
  }
  void u64_array(std::span<const std::uint64_t> values) {
    u32(static_cast<std::uint32_t>(values.size()));
    for (std::uint64_t v : values) u64(v);
  }

 private:
  template <std::size_t N>
  void le(std::uint64_t v) {
    const std::size_t at = out_.size();
    out_.resize(at + N);
    std::uint8_t* p = out_.data() + at;
    for (std::size_t i = 0; i < N; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
  }

  std::vector<std::uint8_t>& out_;
};

}  // namespace strider::protocol
