#pragma once
// Individual and lease ids on the wire (docs/server.md).
//
// Individual id (u64):  bit 63       verification re-evaluation
//                       bits 40..62  run id (1 .. 2^23 - 1)
//                       bits 20..39  generation (0 .. 2^20 - 1)
//                       bits 0..19   index in the generation (0 .. 2^20 - 1)
// Lease id (u64):       bit 63 clear: run << 40 | counter, persisted in the
//                         leases table; the counter continues after a restart
//                         from the highest id stored for the run;
//                       bit 63 set: a verification or duplicate ("side")
//                         lease held only in memory.
// The run in both ids routes a message to its run without any lookup table.
#include <cstdint>
#include <optional>

namespace strider::server {

inline constexpr std::uint64_t kSideBit = std::uint64_t{1} << 63;
inline constexpr int kRunShift = 40;
inline constexpr int kGenerationShift = 20;
inline constexpr std::uint64_t kMaxRun = (std::uint64_t{1} << 23) - 1;
inline constexpr std::uint64_t kMaxGeneration = (std::uint64_t{1} << 20) - 1;
inline constexpr std::uint64_t kMaxIndex = (std::uint64_t{1} << 20) - 1;
inline constexpr std::uint64_t kLeaseCounterMask = (std::uint64_t{1} << kRunShift) - 1;

struct IndividualKey {
  std::int64_t run = 0;
  int generation = 0;
  int index = 0;
  bool verification = false;
  bool operator==(const IndividualKey&) const = default;
};

// Precondition: run <= kMaxRun, generation <= kMaxGeneration, index <= kMaxIndex.
constexpr std::uint64_t encode_individual(const IndividualKey& k) {
  return (k.verification ? kSideBit : 0) | (static_cast<std::uint64_t>(k.run) << kRunShift) |
         (static_cast<std::uint64_t>(k.generation) << kGenerationShift) | static_cast<std::uint64_t>(k.index);
}

constexpr IndividualKey decode_individual(std::uint64_t id) {
  return IndividualKey{static_cast<std::int64_t>((id >> kRunShift) & kMaxRun),
                       static_cast<int>((id >> kGenerationShift) & kMaxGeneration), static_cast<int>(id & kMaxIndex),
                       (id & kSideBit) != 0};
}

constexpr bool is_side_lease(std::uint64_t lease_id) { return (lease_id & kSideBit) != 0; }
constexpr std::int64_t lease_run(std::uint64_t lease_id) {
  return static_cast<std::int64_t>((lease_id >> kRunShift) & kMaxRun);
}
constexpr std::uint64_t first_lease_id(std::int64_t run) {
  return (static_cast<std::uint64_t>(run) << kRunShift) | 1;
}

}  // namespace strider::server
