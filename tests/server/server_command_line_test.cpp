// strider-server's command line (common/flags): each problem exits 2 with a
// message naming the flag, before anything is opened or bound.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/shell_command.hpp"

namespace strider {
namespace {

testing::CommandResult server(const std::string& args) {
  return testing::run_executable(STRIDER_SERVER_EXE, args, 20);
}

TEST(ServerCommandLine, EveryProblemNamesTheFlagAndExitsTwo) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"--bogus", "strider-server: unknown option --bogus"},
           {"--db", "strider-server: missing value after --db"},
           {"--db a.db --db b.db --listen 127.0.0.1:0", "strider-server: --db given twice"},
           {"--db a.db --listen 127.0.0.1:0 stray", "strider-server: unknown option stray"},
           {"--db a.db --listen 127.0.0.1:0 --lease-seconds 0",
            "strider-server: --lease-seconds must be a whole number from 1 to 86400, got '0'"},
           {"--db a.db --listen 127.0.0.1:0 --verification-seconds=x",
            "strider-server: --verification-seconds must be a whole number from 1 to 86400, got 'x'"},
           {"--listen 127.0.0.1:0", "strider-server: --db FILE is required"},
           {"--db a.db --http-no-token-on-loopback --listen 127.0.0.1:0",
            "strider-server: --http-no-token-on-loopback needs --http ADDR:PORT"},
       }) {
    const testing::CommandResult r = server(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind(c.message + "\n", 0), 0u) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find("usage: strider-server"), std::string::npos) << c.args;
  }
  const testing::CommandResult help = server("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_EQ(help.out.rfind("usage: strider-server", 0), 0u) << help.out;
}

}  // namespace
}  // namespace strider
