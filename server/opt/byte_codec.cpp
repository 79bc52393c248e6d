#include "server/opt/byte_codec.hpp"

#include <bit>

namespace strider::opt {

void ByteWriter::u32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void ByteWriter::u64(std::uint64_t v) {
  // Little-endian by construction; one resize instead of eight push_backs
  // (a saved population is ~60,000 of these per generation).
  std::uint8_t le[8];
  for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(v >> (8 * i));
  bytes_.insert(bytes_.end(), le, le + 8);
}
void ByteWriter::f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
void ByteWriter::str(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  raw(s);
}
void ByteWriter::raw(std::string_view s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }

bool ByteReader::u8(std::uint8_t& v) {
  if (remaining() < 1) return false;
  v = bytes_[pos_++];
  return true;
}
bool ByteReader::u32(std::uint32_t& v) {
  if (remaining() < 4) return false;
  v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(bytes_[pos_++]) << (8 * i);
  return true;
}
bool ByteReader::u64(std::uint64_t& v) {
  if (remaining() < 8) return false;
  v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(bytes_[pos_++]) << (8 * i);
  return true;
}
bool ByteReader::f64(double& v) {
  std::uint64_t bits;
  if (!u64(bits)) return false;
  v = std::bit_cast<double>(bits);
  return true;
}
bool ByteReader::str(std::string& s, std::size_t max_length) {
  std::uint32_t n;
  if (!u32(n) || n > max_length) return false;
  return raw(n, s);
}
bool ByteReader::raw(std::size_t n, std::string& s) {
  if (remaining() < n) return false;
  s.assign(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
  pos_ += n;
  return true;
}

}  // namespace strider::opt
