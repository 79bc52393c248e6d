#include "common/protocol/byte_reader.hpp"

#include <bit>
#include <cstring>

namespace strider::protocol {

std::string Field::str() const {
  std::string s(name);
  if (index >= 0) s += "[" + std::to_string(index) + "]";
  if (!member.empty()) {
    s += ".";
    s += member;
  }
  return s;
}

void ByteReader::reject(const Field& f, std::string message) {
  if (errors_.size() >= kMaxDiagnostics) return;
  Diagnostic d;
  d.element = std::string(message_);
  d.attribute = f.str();
  d.message = std::move(message);
  errors_.push_back(std::move(d));
}

void ByteReader::structural(const Field& f, std::string message) {
  if (broken_) return;
  reject(f, std::move(message));
  broken_ = true;
}

const std::uint8_t* ByteReader::take(const Field& f, std::size_t n) {
  if (broken_) return nullptr;
  if (remaining() < n) {
    structural(f, "body truncated: field needs " + std::to_string(n) + " bytes, " +
                      std::to_string(remaining()) + " left");
    return nullptr;
  }
  return cursor_.take(n);
}

std::uint8_t ByteReader::u8(const Field& f) {
  const auto* p = take(f, 1);
  return p ? *p : 0;
}

bool ByteReader::boolean(const Field& f) {
  const auto* p = take(f, 1);
  if (!p) return false;
  if (*p > 1) reject(f, "flag must be 0 or 1, got " + std::to_string(*p));
  return *p == 1;
}

std::uint16_t ByteReader::u16(const Field& f) {
  const auto* p = take(f, 2);
  return p ? static_cast<std::uint16_t>(load_le(p, 2)) : 0;
}

std::uint32_t ByteReader::u32(const Field& f) {
  const auto* p = take(f, 4);
  return p ? static_cast<std::uint32_t>(load_le(p, 4)) : 0;
}

std::uint64_t ByteReader::u64(const Field& f) {
  const auto* p = take(f, 8);
  return p ? load_le(p, 8) : 0;
}

double ByteReader::f64(const Field& f) {
  const auto* p = take(f, 8);
  return p ? std::bit_cast<double>(load_le(p, 8)) : 0.0;
}

void ByteReader::bytes(const Field& f, std::span<std::uint8_t> out) {
  const auto* p = take(f, out.size());
  if (p && !out.empty()) std::memcpy(out.data(), p, out.size());
}

std::uint32_t ByteReader::count(const Field& f, std::uint32_t limit, std::size_t min_element_bytes) {
  const std::uint32_t n = u32(f);
  if (broken_) return 0;
  if (n > limit) {
    structural(f, "count " + std::to_string(n) + " exceeds the limit of " + std::to_string(limit));
    return 0;
  }
  if (min_element_bytes > 0 && remaining() / min_element_bytes < n) {
    structural(f, "body truncated: " + std::to_string(n) + " elements need at least " +
                      std::to_string(std::uint64_t(n) * min_element_bytes) + " bytes, " +
                      std::to_string(remaining()) + " left");
    return 0;
  }
  return n;
}

std::string ByteReader::string(const Field& f, std::uint32_t max_bytes) {
  const std::uint32_t n = u32(f);
  if (broken_) return {};
  if (n > max_bytes) {
    structural(f, "string of " + std::to_string(n) + " bytes exceeds the limit of " +
                      std::to_string(max_bytes));
    return {};
  }
  const auto* p = take(f, n);
  return p ? std::string(reinterpret_cast<const char*>(p), n) : std::string();
}

void ByteReader::f64_array(const Field& f, std::uint32_t max_count, std::vector<double>& out) {
  const std::uint32_t n = count(f, max_count, 8);
  const auto* p = take(f, std::size_t(n) * 8);
  if (!p) return;
  out.resize(n);
  if (n == 0) return;  // memcpy to an empty vector's null data() is undefined
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out.data(), p, std::size_t(n) * 8);
  } else {
    for (std::uint32_t i = 0; i < n; ++i) out[i] = std::bit_cast<double>(load_le(p + 8 * i, 8));
  }
}

void ByteReader::u64_array(const Field& f, std::uint32_t max_count, std::vector<std::uint64_t>& out) {
  const std::uint32_t n = count(f, max_count, 8);
  const auto* p = take(f, std::size_t(n) * 8);
  if (!p) return;
  out.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) out[i] = load_le(p + 8 * i, 8);
}

void ByteReader::finish() {
  if (broken_ || remaining() == 0) return;
  const std::size_t n = remaining();
  structural(Field{"body"}, std::to_string(n) + (n == 1 ? " trailing byte" : " trailing bytes") +
                                " after the last field");
}

bool valid_utf8(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    int len;
    std::uint32_t cp;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
      cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;  // continuation byte first, or 0xC0/0xC1/0xF5+ (never valid)
    }
    if (n - i < static_cast<std::size_t>(len)) return false;
    for (int k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0u) != 0x80u) return false;
      cp = (cp << 6) | (s[i + k] & 0x3Fu);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    i += static_cast<std::size_t>(len);
  }
  return true;
}

}  // namespace strider::protocol
