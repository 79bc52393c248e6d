#pragma once
// Maps a byte offset in a text to its 1-based line number, for diagnostics.
// A line break is "\n", "\r\n" or a lone "\r".
#include <cstddef>
#include <string_view>
#include <vector>

namespace strider::model_detail {

class SourceLines {
 public:
  explicit SourceLines(std::string_view text);
  // 1-based line of the byte at `offset`; offsets past the end give the last line.
  int line_at(std::size_t offset) const;

 private:
  std::vector<std::size_t> line_starts_;  // offset of the first byte of each line
};

}  // namespace strider::model_detail
