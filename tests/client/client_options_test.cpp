#include "client/client_options.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

#include "client/build_fingerprint.hpp"
#include "tests/support/result_value.hpp"

namespace strider::client {
namespace {

Result<ClientOptions> parse(std::vector<std::string_view> args) { return parse_client_options(args); }

using strider::testing::first_error;

std::string temp_file(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

TEST(ClientOptions, ParsesAddressForms) {
  struct Form {
    std::string text, host, port, str;
  };
  for (const Form& f : {Form{"127.0.0.1:7878", "127.0.0.1", "7878", "127.0.0.1:7878"},
                        Form{"[::1]:7878", "::1", "7878", "[::1]:7878"},
                        Form{"fe80::1:9000", "fe80::1", "9000", "[fe80::1]:9000"},
                        Form{"strider-head.example.org:7878", "strider-head.example.org", "7878",
                             "strider-head.example.org:7878"}}) {
    auto e = parse_endpoint(f.text);
    ASSERT_TRUE(e.ok()) << f.text;
    EXPECT_EQ(e->host, f.host) << f.text;
    EXPECT_EQ(e->port, f.port) << f.text;
    EXPECT_EQ(e->str(), f.str) << f.text;
  }
}

TEST(ClientOptions, RejectsBadAddressesNamingTheOption) {
  const std::string option = "strider-client: option '--connect': ";
  EXPECT_EQ(first_error(parse_endpoint("localhost")), option + "expects ADDR:PORT, got 'localhost' (no port)");
  EXPECT_EQ(first_error(parse_endpoint("host:0")),
            option + "expects a port from 1 to 65535 after the last ':', got '0'");
  EXPECT_EQ(first_error(parse_endpoint("[::1]7878")),
            option + "expects ADDR:PORT with an IPv6 address as [ADDR]:PORT, got '[::1]7878'");
  EXPECT_EQ(first_error(parse_endpoint(":7878")), option + "expects ADDR:PORT, got ':7878' (no address)");
}

TEST(ClientOptions, DefaultsAndValues) {
  auto r = parse({"--connect", "127.0.0.1:1", "--client-id", "node-7", "--batch", "2", "--max-evaluations", "10",
                  "--exit-when-idle", "3", "--eval-delay-ms", "50", "--corrupt-fitness"});
  ASSERT_TRUE(r.ok()) << first_error(r);
  EXPECT_EQ(r->threads, std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(r->client_id, "node-7");
  EXPECT_EQ(r->batch, 2u);
  EXPECT_EQ(r->max_evaluations, 10u);
  EXPECT_EQ(r->exit_when_idle, std::chrono::milliseconds(3000));
  EXPECT_EQ(r->eval_delay, std::chrono::milliseconds(50));
  EXPECT_TRUE(r->corrupt_fitness);
  EXPECT_TRUE(r->token.empty());
  auto t = parse({"--connect", "127.0.0.1:1", "--threads", "3"});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->threads, 3u);
  EXPECT_TRUE(valid_client_id(t->client_id)) << t->client_id;
}

TEST(ClientOptions, ReportsEveryBadOption) {
  auto r = parse({"--connect", "127.0.0.1:1", "--threads", "0", "--client-id", "a b", "--frobnicate"});
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 3u);
  EXPECT_EQ(r.errors()[0].str(), "strider-client: option '--threads': expects a whole number from 1 to 4096, got '0'");
  EXPECT_EQ(r.errors()[1].str(),
            "strider-client: option '--client-id': expects 1 to 64 characters of A-Z a-z 0-9 . _ : -, got 'a b'");
  EXPECT_EQ(r.errors()[2].str(), "strider-client: option '--frobnicate': unknown option (see --help)");
  EXPECT_EQ(first_error(parse({})), "strider-client: option '--connect': is required: strider-client --connect ADDR:PORT");
  EXPECT_EQ(first_error(parse({"--connect"})), "strider-client: option '--connect': needs a value");
  EXPECT_EQ(first_error(parse({"--connect", "h:1", "--threads", "1", "--threads", "2"})),
            "strider-client: option '--threads': given twice");
  EXPECT_EQ(first_error(parse({"--connect", "h:1", "--threads", "64", "--batch", "100"})),
            "strider-client: option '--batch': threads x batch = 6400 exceeds the 4096 genomes of one work request");
  EXPECT_TRUE(parse({"--help"})->help);
}

TEST(ClientOptions, TokenFileIsWholeFileWithoutTrailingNewline) {
  const std::string path = temp_file("token-ok", "0123456789abcdef-token\n");
  auto r = parse({"--connect", "127.0.0.1:1", "--token-file", path});
  ASSERT_TRUE(r.ok()) << first_error(r);
  EXPECT_EQ(r->token, "0123456789abcdef-token");
}

// The reading itself is tests/protocol's (TokenFile); here, that its
// refusals reach the command line naming the option and the file.
TEST(ClientOptions, RefusesEmptyShortAndMissingTokens) {
  const std::string empty = temp_file("token-empty", "\n");
  EXPECT_EQ(first_error(parse({"--connect", "127.0.0.1:1", "--token-file", empty})),
            "strider-client: option '--token-file': " + empty + ": token file: the token is empty");
  const std::string short_token = temp_file("token-short", "abc\n");
  EXPECT_EQ(first_error(parse({"--connect", "127.0.0.1:1", "--token-file", short_token})),
            "strider-client: option '--token-file': " + short_token +
                ": token file: the token is 3 bytes; at least 16 are required");
  const std::string missing = ::testing::TempDir() + "/no-such-token";
  EXPECT_EQ(first_error(parse({"--connect", "127.0.0.1:1", "--token-file", missing})),
            "strider-client: option '--token-file': " + missing + ": token file: cannot read: No such file or directory");
}

TEST(BuildFingerprint, NamesCompilerOdeLibcAndFlags) {
  const std::string f = build_fingerprint();
  EXPECT_LE(f.size(), 512u);
  EXPECT_NE(f.find("ODE 0."), std::string::npos) << f;
  EXPECT_NE(f.find("glibc "), std::string::npos) << f;
  EXPECT_NE(f.find("-ffp-contract=off"), std::string::npos) << f;
  for (char c : f) EXPECT_TRUE(c >= 0x20 && c <= 0x7E) << f;
  EXPECT_EQ(f, build_fingerprint());
}

}  // namespace
}  // namespace strider::client
