#pragma once
// Result<T>: a value, or the diagnostics explaining why there is none.
// Used at every boundary with untrusted input; exceptions are kept for
// programming errors only.
#include <cassert>
#include <optional>
#include <utility>

#include "common/core/diagnostic.hpp"

namespace strider {

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Diagnostics errors) : errors_(std::move(errors)) { assert(!errors_.empty()); }
  static Result failure(Diagnostic d) { return Result(Diagnostics{std::move(d)}); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { assert(ok()); return *value_; }
  T& value() & { assert(ok()); return *value_; }
  T&& value() && { assert(ok()); return std::move(*value_); }
  const T* operator->() const { return &value(); }
  const Diagnostics& errors() const { return errors_; }

 private:
  std::optional<T> value_;
  Diagnostics errors_;
};

}  // namespace strider
