#include "common/protocol/token_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/store/temp_dir.hpp"

namespace strider::protocol {
namespace {

const std::string kToken = "0123456789abcdef-cluster";

// The server and the client read their token with this one function.
TEST(TokenFile, WholeFileWithTrailingLineEndsStripped) {
  store::testing::TempDir dir;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.file(name)) << text;
    return dir.file(name);
  };
  EXPECT_EQ(read_token_file(write("ok", kToken + "\n")).value(), kToken);
  EXPECT_EQ(read_token_file(write("crlf", kToken + "\r\n")).value(), kToken);
  EXPECT_EQ(read_token_file(write("inner", "0123456789 abcdef\nx\n")).value(), "0123456789 abcdef\nx");
}

TEST(TokenFile, RefusesEmptyShortAndMissingTokensNamingTheFile) {
  store::testing::TempDir dir;
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.file(name)) << text;
    return dir.file(name);
  };
  const std::string empty = write("empty", "\n");
  EXPECT_EQ(read_token_file(empty).errors()[0].str(), empty + ": token file: the token is empty");
  const std::string shorty = write("short", "abc\n");
  EXPECT_EQ(read_token_file(shorty).errors()[0].str(),
            shorty + ": token file: the token is 3 bytes; at least 16 are required");
  EXPECT_EQ(read_token_file(dir.file("missing")).errors()[0].str(),
            dir.file("missing") + ": token file: cannot read: No such file or directory");
}

}  // namespace
}  // namespace strider::protocol
