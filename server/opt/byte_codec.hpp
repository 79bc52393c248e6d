#pragma once
// Little-endian binary writer/reader for saved optimiser state. Doubles are
// stored as their raw IEEE-754 bits so a restored run continues bit for bit.
// The reader never reads past the end: every getter reports failure instead,
// because saved state comes back from the database (untrusted input).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace strider::opt {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void f64(double v);
  void str(std::string_view s);  // u32 length + bytes
  void raw(std::string_view s);  // bytes only (magic)
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  bool u8(std::uint8_t& v);
  bool u32(std::uint32_t& v);
  bool u64(std::uint64_t& v);
  bool f64(double& v);
  bool str(std::string& s, std::size_t max_length);
  bool raw(std::size_t n, std::string& s);
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace strider::opt
