#include "common/core/diagnostic.hpp"

#include <gtest/gtest.h>

namespace strider {

TEST(Diagnostic, FormatsAllParts) {
  Diagnostic d{"m.xml", 12, "segment 'thigh'", "mass_kg", "must be > 0, got -1"};
  EXPECT_EQ(d.str(), "m.xml:12: segment 'thigh' attribute 'mass_kg': must be > 0, got -1");
}

TEST(Diagnostic, LeavesOutEmptyParts) {
  Diagnostic d{"m.xml", 0, "", "", "cannot open file"};
  EXPECT_EQ(d.str(), "m.xml: cannot open file");
}

}  // namespace strider
