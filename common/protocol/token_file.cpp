#include "common/protocol/token_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace strider::protocol {

Result<std::string> read_token_file(const std::string& path) {
  auto fail = [&](const std::string& why) {
    return Result<std::string>::failure(Diagnostic{path, 0, "token file", "", why});
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string token = buffer.str();
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r')) token.pop_back();
  if (token.empty()) return fail("the token is empty");
  if (token.size() < kMinTokenBytes)
    return fail("the token is " + std::to_string(token.size()) + " bytes; at least " + std::to_string(kMinTokenBytes) +
                " are required");
  return token;
}

}  // namespace strider::protocol
