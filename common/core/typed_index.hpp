#pragma once
// Typed indices: a SegmentIndex cannot be passed where a MuscleIndex is
// expected, so swapped arguments are a compile error.
#include <cstddef>
#include <compare>

namespace strider {

template <class Tag>
struct TypedIndex {
  std::size_t value = 0;
  constexpr TypedIndex() = default;
  constexpr explicit TypedIndex(std::size_t v) : value(v) {}
  constexpr auto operator<=>(const TypedIndex&) const = default;
};

using SegmentIndex = TypedIndex<struct SegmentTag>;
using JointIndex = TypedIndex<struct JointTag>;
using MuscleIndex = TypedIndex<struct MuscleTag>;
using ContactIndex = TypedIndex<struct ContactTag>;

}  // namespace strider
