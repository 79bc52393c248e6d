#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// A flat JSON object writer for command output: keys in insertion order,
// numbers printed so they read back exactly, non-finite numbers as null.
#include <string>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace strider::cli {

class JsonWriter {
 public:
  void number(const std::string& key, double value);
  void integer(const std::string& key, long long value);
  void boolean(const std::string& key, bool value);
  void string(const std::string& key, const std::string& value);
  void null(const std::string& key);
  // Inserts already-formatted JSON (an array or object) as the value.
  void raw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_ + "}"; }

  static std::string quote(const std::string& text);
  static std::string format(double value);

 private:
  void key(const std::string& k);
  std::string body_;
};

inline std::string JsonWriter::quote(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

inline std::string JsonWriter::format(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

inline void JsonWriter::key(const std::string& k) {
  if (!body_.empty()) body_ += ",";
  body_ += quote(k) + ":";
}

inline void JsonWriter::number(const std::string& k, double value) { key(k); body_ += format(value); }
inline void JsonWriter::integer(const std::string& k, long long value) { key(k); body_ += std::to_string(value); }
inline void JsonWriter::boolean(const std::string& k, bool value) { key(k); body_ += value ? "true" : "false"; }
inline void JsonWriter::string(const std::string& k, const std::string& value) { key(k); body_ += quote(value); }
inline void JsonWriter::null(const std::string& k) { key(k); body_ += "null"; }
inline void JsonWriter::raw(const std::string& k, const std::string& json) { key(k); body_ += json; }

}  // namespace strider::cli
