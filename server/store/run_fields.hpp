#pragma once
// A run's settings, declared once (record_fields.hpp): the runs table's
// columns that create_run writes and StoreReader::run_info reads back.
// Adding a setting is a RunInfo member, a line here and a db/ migration
// adding its column. Beside the list: the state (an enum), the optimiser's
// kind (taken from the optimiser create_run is given), the generation and
// the times, which the run's progress updates. No JSON record carries
// the settings as they are (json_key nullptr).
#include <array>

#include "server/store/record_fields.hpp"
#include "server/store/store_types.hpp"

namespace strider::store {

using RunField = RecordField<RunInfo>;

inline const std::array<RunField, 7>& run_fields() {
  static const std::array<RunField, 7> fields = {{
      {"name", nullptr, &RunInfo::name},
      {"model_hash", nullptr, &RunInfo::model_hash},
      {"objective", nullptr, &RunInfo::objective},
      {"seed", nullptr, &RunInfo::seed},
      {"ga_params", nullptr, &RunInfo::ga_params},
      {"parent_run", nullptr, &RunInfo::parent_run},
      {"spot_check_fraction", nullptr, &RunInfo::spot_check_fraction},
  }};
  return fields;
}

}  // namespace strider::store
