#include "common/core/byte_codec.hpp"

#include <bit>

namespace strider {

std::uint64_t load_le(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t(p[i]) << (8 * i);
  return v;
}

void ByteWriter::le(std::uint64_t v, std::size_t n) {
  // One resize instead of n push_backs (a saved population is ~60,000
  // doubles per generation).
  const std::size_t at = out_.size();
  out_.resize(at + n);
  std::uint8_t* p = out_.data() + at;
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

void ByteWriter::f64(double v) { le(std::bit_cast<std::uint64_t>(v), 8); }

void ByteWriter::raw(std::string_view s) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
  out_.insert(out_.end(), p, p + s.size());
}

void ByteWriter::string(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  raw(s);
}

void ByteWriter::f64_array(std::span<const double> values) {
  u32(static_cast<std::uint32_t>(values.size()));
  if (values.empty()) return;
  if constexpr (std::endian::native == std::endian::little) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
    out_.insert(out_.end(), p, p + values.size_bytes());
  } else {
    for (double v : values) f64(v);
  }
}

void ByteWriter::u64_array(std::span<const std::uint64_t> values) {
  u32(static_cast<std::uint32_t>(values.size()));
  for (std::uint64_t v : values) u64(v);
}

const std::uint8_t* ByteCursor::take(std::size_t n) {
  if (remaining() < n) return nullptr;
  const std::uint8_t* p = bytes_.data() + pos_;
  pos_ += n;
  return p;
}

bool ByteCursor::u8(std::uint8_t& v) {
  const auto* p = take(1);
  if (p) v = *p;
  return p != nullptr;
}

bool ByteCursor::u16(std::uint16_t& v) {
  const auto* p = take(2);
  if (p) v = static_cast<std::uint16_t>(load_le(p, 2));
  return p != nullptr;
}

bool ByteCursor::u32(std::uint32_t& v) {
  const auto* p = take(4);
  if (p) v = static_cast<std::uint32_t>(load_le(p, 4));
  return p != nullptr;
}

bool ByteCursor::u64(std::uint64_t& v) {
  const auto* p = take(8);
  if (p) v = load_le(p, 8);
  return p != nullptr;
}

bool ByteCursor::f64(double& v) {
  std::uint64_t bits = 0;
  if (!u64(bits)) return false;
  v = std::bit_cast<double>(bits);
  return true;
}

bool ByteCursor::str(std::string& s, std::size_t max_length) {
  std::uint32_t n = 0;
  if (!u32(n) || n > max_length) return false;
  return raw(n, s);
}

bool ByteCursor::raw(std::size_t n, std::string& s) {
  const auto* p = take(n);
  if (p) s.assign(reinterpret_cast<const char*>(p), n);
  return p != nullptr;
}

}  // namespace strider
