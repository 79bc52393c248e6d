#pragma once
// A diagnostic is one problem found in untrusted input (a model file, a
// network frame, a database row). Parsers collect every diagnostic instead of
// stopping at the first, so a user can fix a file in one pass.
#include <string>
#include <vector>

namespace strider {

struct Diagnostic {
  std::string file;       // input name (path, "<inline>", peer address)
  int line = 0;           // 1-based; 0 when unknown
  std::string element;    // e.g. "muscle 'hip_extensor_left'"; may be empty
  std::string attribute;  // e.g. "fibre_length_m"; may be empty
  std::string message;    // what is wrong, in plain words

  // "file:line: element attribute: message" (empty parts left out).
  std::string str() const;
};

using Diagnostics = std::vector<Diagnostic>;

// All diagnostics, one per line.
std::string to_string(const Diagnostics& diagnostics);

}  // namespace strider
