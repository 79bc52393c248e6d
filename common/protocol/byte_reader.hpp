#pragma once
// ByteReader: reads little-endian fields (common/core/byte_codec.hpp) from an
// untrusted message body and records what went wrong, naming the message and
// the field. A structural error (the body ends inside a field, a count over
// its limit) stops the read: later reads return zero and record nothing. A
// semantic error (reject(): a NaN fitness, a bad enum value) is recorded and
// reading goes on, so one decode reports every bad item (up to
// kMaxDiagnostics).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/byte_codec.hpp"
#include "common/core/diagnostic.hpp"

namespace strider::protocol {

// A field path for messages: "lease_id", "items[3]", "items[3].genome".
struct Field {
  std::string_view name;
  std::int64_t index = -1;      // < 0: no index
  std::string_view member = {};  // empty: no member
  std::string str() const;
};

class ByteReader {
 public:
  static constexpr std::size_t kMaxDiagnostics = 16;

  ByteReader(std::span<const std::uint8_t> body, std::string_view message_name)
      : cursor_(body), message_(message_name) {}

  std::uint8_t u8(const Field& f);
  bool boolean(const Field& f);  // the byte must be 0 or 1
  std::uint16_t u16(const Field& f);
  std::uint32_t u32(const Field& f);
  std::uint64_t u64(const Field& f);
  double f64(const Field& f);
  // Exactly out.size() raw bytes.
  void bytes(const Field& f, std::span<std::uint8_t> out);
  // A u32 element count: structural error if over `limit` or if the bytes
  // left cannot hold count * min_element_bytes, so no container is sized
  // from a count the body does not back.
  std::uint32_t count(const Field& f, std::uint32_t limit, std::size_t min_element_bytes);
  // u32 byte length + bytes; structural error over max_bytes. Contents are
  // not checked here (see valid_utf8 / the message decoders).
  std::string string(const Field& f, std::uint32_t max_bytes);
  // u32 count + f64 values; structural error over max_count.
  void f64_array(const Field& f, std::uint32_t max_count, std::vector<double>& out);
  void u64_array(const Field& f, std::uint32_t max_count, std::vector<std::uint64_t>& out);

  // Records a structural error if bytes remain after the last field.
  void finish();

  // Records a semantic error and goes on reading.
  void reject(const Field& f, std::string message);

  bool broken() const { return broken_; }
  bool ok() const { return errors_.empty(); }
  std::size_t remaining() const { return cursor_.remaining(); }
  Diagnostics take_errors() { return std::move(errors_); }

 private:
  const std::uint8_t* take(const Field& f, std::size_t n);
  void structural(const Field& f, std::string message);

  ByteCursor cursor_;
  std::string_view message_;
  bool broken_ = false;
  Diagnostics errors_;
};

// True when `text` is well-formed UTF-8 (no overlong forms, no surrogates,
// nothing above U+10FFFF).
bool valid_utf8(std::string_view text);

}  // namespace strider::protocol
