#include "common/protocol/frame_decoder.hpp"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/protocol/crc32c.hpp"

namespace strider::protocol {
namespace {

constexpr std::size_t kRetainedBodyBytes = 256 * 1024;

std::uint32_t load_le(const std::uint8_t* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint32_t(p[i]) << (8 * i);
  return v;
}

// 'GET ' when printable, otherwise the bytes in hex: an operator can tell an
// HTTP probe or TLS hello from a peer speaking another byte order.
std::string describe_magic(const std::uint8_t* p) {
  bool printable = true;
  for (int i = 0; i < 4; ++i) printable = printable && p[i] >= 0x20 && p[i] < 0x7F;
  if (printable) return "'" + std::string(reinterpret_cast<const char*>(p), 4) + "'";
  char buf[32];
  std::snprintf(buf, sizeof buf, "bytes %02x %02x %02x %02x", p[0], p[1], p[2], p[3]);
  return buf;
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

}  // namespace

void FrameDecoder::set_versions(std::uint16_t min_version, std::uint16_t max_version) {
  assert(min_version <= max_version);
  options_.min_version = min_version;
  options_.max_version = max_version;
}

void FrameDecoder::fail(const char* field, std::string message) {
  Diagnostic d;
  d.element = "frame at byte " + std::to_string(frame_start_);
  d.attribute = field;
  d.message = std::move(message);
  error_ = std::move(d);
  body_.clear();
  body_.shrink_to_fit();
}

// Checks every header field whose last byte arrived in [before, after).
void FrameDecoder::check_header_prefix(std::size_t before, std::size_t after) {
  const std::uint8_t* h = header_bytes_.data();
  if (before < 4 && after >= 4 && std::memcmp(h, kMagic.data(), 4) != 0) {
    fail("magic", "bad magic: expected 'STRD' got " + describe_magic(h));
    return;
  }
  if (before < 6 && after >= 6) {
    header_.version = static_cast<std::uint16_t>(load_le(h + 4, 2));
    if (header_.version < options_.min_version || header_.version > options_.max_version) {
      std::string supported = std::to_string(options_.min_version);
      if (options_.max_version != options_.min_version)
        supported += " to " + std::to_string(options_.max_version);
      fail("version", "unsupported protocol version " + std::to_string(header_.version) +
                          " (supported: " + supported + ")");
      return;
    }
  }
  if (before < 8 && after >= 8) {
    const auto type = static_cast<std::uint16_t>(load_le(h + 6, 2));
    if (!is_known_message_type(type)) {
      fail("type", "unknown message type " + std::to_string(type));
      return;
    }
    header_.type = static_cast<MessageType>(type);
  }
  if (before < 12 && after >= 12) {
    header_.body_bytes = load_le(h + 8, 4);
    if (header_.body_bytes > options_.max_body_bytes) {
      fail("length", "body length " + std::to_string(header_.body_bytes) +
                         " bytes exceeds the maximum of " +
                         std::to_string(options_.max_body_bytes));
      return;
    }
  }
  if (before < 16 && after >= 16) header_.checksum = load_le(h + 12, 4);
}

std::size_t FrameDecoder::feed(std::span<const std::uint8_t> bytes) {
  if (error_) return 0;
  if (frame_ready_) {
    frame_ready_ = false;
    header_filled_ = 0;
    body_.clear();
    // Keep a lease-sized buffer for reuse, not the memory of a rare big frame.
    if (body_.capacity() > kRetainedBodyBytes) body_ = std::vector<std::uint8_t>();
    frame_start_ = stream_offset_;
  }
  if (bytes.empty()) return 0;  // also keeps a null data() away from memcpy
  std::size_t used = 0;
  if (header_filled_ < kHeaderBytes) {
    const std::size_t take = std::min(kHeaderBytes - header_filled_, bytes.size());
    std::memcpy(header_bytes_.data() + header_filled_, bytes.data(), take);
    const std::size_t before = header_filled_;
    header_filled_ += take;
    used = take;
    check_header_prefix(before, header_filled_);
    if (error_) {
      stream_offset_ += used;
      return used;
    }
    if (header_filled_ < kHeaderBytes) {
      stream_offset_ += used;
      return used;
    }
  }
  const std::size_t want = header_.body_bytes - body_.size();
  const std::size_t take = std::min(want, bytes.size() - used);
  // Grow with the bytes that actually arrived (a peer announcing 16 MiB and
  // sending nothing costs nothing), geometrically, but never past the
  // announced length, which is <= max_body_bytes.
  if (body_.size() + take > body_.capacity())
    body_.reserve(std::min<std::size_t>(header_.body_bytes,
                                        std::max(body_.size() + take, 2 * body_.capacity())));
  body_.insert(body_.end(), bytes.begin() + static_cast<std::ptrdiff_t>(used),
               bytes.begin() + static_cast<std::ptrdiff_t>(used + take));
  used += take;
  stream_offset_ += used;
  if (body_.size() == header_.body_bytes) {
    const std::uint32_t actual = crc32c(body_);
    if (actual != header_.checksum) {
      fail("checksum", "checksum mismatch: header says " + hex32(header_.checksum) +
                           ", body has " + hex32(actual));
      return used;
    }
    frame_ready_ = true;
  }
  return used;
}

std::optional<FrameView> FrameDecoder::frame() const {
  if (!frame_ready_) return std::nullopt;
  return FrameView{header_.version, header_.type, body_};
}

std::optional<Diagnostic> FrameDecoder::finish() {
  if (error_) return error_;
  if (frame_ready_ || header_filled_ == 0) return std::nullopt;
  if (header_filled_ < kHeaderBytes) {
    fail("header", "stream ended inside a frame header: " + std::to_string(header_filled_) +
                       " of " + std::to_string(kHeaderBytes) + " bytes");
  } else {
    fail("body", "stream ended inside a " + std::string(message_type_name(header_.type)) +
                     " body: " + std::to_string(body_.size()) + " of " +
                     std::to_string(header_.body_bytes) + " bytes");
  }
  return error_;
}

}  // namespace strider::protocol
