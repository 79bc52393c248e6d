#pragma once
// The one little-endian byte layout of everything Strider stores or sends:
// protocol frames, saved optimiser state, genome blobs and lease index lists.
// Doubles travel as their raw IEEE-754 bits, so a value read back is the
// value written, bit for bit.
//
// ByteWriter appends fields; ByteCursor reads them back and never reads past
// the end (every getter reports failure instead), because the bytes come
// from the network or the database. protocol::ByteReader adds field names
// and diagnostics on top of ByteCursor.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace strider {

// The n-byte little-endian value at p (n <= 8).
std::uint64_t load_le(const std::uint8_t* p, std::size_t n);

// Appends to the caller's buffer (a connection reuses one allocation).
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(v); }
  void boolean(bool v) { out_.push_back(v ? 1 : 0); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void f64(double v);
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void raw(std::string_view s);     // the bytes only (a magic tag)
  void string(std::string_view s);  // u32 byte length, then the bytes
  void f64_array(std::span<const double> values);  // u32 count, then the values
  void u64_array(std::span<const std::uint64_t> values);

 private:
  void le(std::uint64_t v, std::size_t n);

  std::vector<std::uint8_t>& out_;
};

class ByteCursor {
 public:
  explicit ByteCursor(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  bool u8(std::uint8_t& v);
  bool u16(std::uint16_t& v);
  bool u32(std::uint32_t& v);
  bool u64(std::uint64_t& v);
  bool f64(double& v);
  bool str(std::string& s, std::size_t max_length);  // u32 length + bytes
  bool raw(std::size_t n, std::string& s);
  // The next n bytes, or nullptr (and nothing consumed) if fewer remain.
  const std::uint8_t* take(std::size_t n);
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace strider
