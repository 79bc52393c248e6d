#pragma once
// The metrics a simulator client reports beside fitness and `fell`, declared
// once. Each X(name) is a double with that name in sim::EvaluationResult,
// protocol::ResultItem (on the wire in this order, docs/protocol.md),
// store::EvaluationMetrics (as an optional), the `individuals` column and the
// JSON key of `strider best --json`. Adding a metric: a line here, its value
// in sim::evaluate, a db/ migration adding its column, and a new protocol
// version (the result layout changes).
#include <cstddef>
#include <iterator>

#define STRIDER_REPORTED_METRICS(X) \
  X(fall_time_s)                    \
  X(speed_m_s)                      \
  X(cycle_time_s)                   \
  X(stride_length_m)                \
  X(metabolic_energy_j)             \
  X(mechanical_energy_j)            \
  X(cost_of_transport_j_kg_m)

namespace strider {

#define STRIDER_METRIC_NAME(name) #name,
inline constexpr const char* kReportedMetricNames[] = {STRIDER_REPORTED_METRICS(STRIDER_METRIC_NAME)};
#undef STRIDER_METRIC_NAME
inline constexpr std::size_t kReportedMetricCount = std::size(kReportedMetricNames);

}  // namespace strider
