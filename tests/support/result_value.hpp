#pragma once
// Reading a Result<T> in a test. value_or_failure: the value a test cannot
// go on without; an error is a test failure that shows the diagnostics
// (before value() itself gives up). first_error / all_errors: the
// diagnostics of a result that must have failed, "<ok>" if it did not, so
// one EXPECT_EQ checks both.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "common/core/result.hpp"

namespace strider::testing {

template <class T>
T value_or_failure(Result<T> r) {
  if (!r.ok()) ADD_FAILURE() << to_string(r.errors());
  return std::move(r).value();
}

template <class T>
std::string first_error(const Result<T>& r) {
  return r.ok() ? std::string("<ok>") : r.errors().front().str();
}

// Every diagnostic, one a line.
template <class T>
std::string all_errors(const Result<T>& r) {
  return r.ok() ? std::string("<ok>") : to_string(r.errors());
}

}  // namespace strider::testing
