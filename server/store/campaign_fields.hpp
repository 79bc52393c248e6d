#pragma once
// A campaign's settings, declared once (record_fields.hpp): the campaigns
// table's columns (the store's INSERT and row reader) and the campaign
// record's JSON keys (its export and import, cli/campaign_record.hpp) all
// come from this list.
// Adding a setting is a CampaignInfo member, a line here and a db/
// migration adding its column. Two parts are not plain columns and are
// written beside the list: the state (an enum) and the morphing rounds'
// optimiser (two columns, or none).
#include <array>

#include "server/store/record_fields.hpp"
#include "server/store/store_types.hpp"

namespace strider::store {

using CampaignField = RecordField<CampaignInfo>;

inline const std::array<CampaignField, 14>& campaign_fields() {
  static const std::array<CampaignField, 14> fields = {{
      {"name", "name", &CampaignInfo::name},
      {"phase", "phase", &CampaignInfo::phase, 1, 2},
      {"outcome", "outcome", &CampaignInfo::outcome},
      {"model_hash", "model_hash", &CampaignInfo::model_hash},
      {"seed", "seed", &CampaignInfo::seed, 0, kMaxSeed},
      {"optimiser_kind", "optimiser", &CampaignInfo::optimiser_kind},
      {"max_tries", "max_tries", &CampaignInfo::max_tries, 1, 1000},
      {"min_rounds", "min_rounds", &CampaignInfo::min_rounds, 0, 100000},
      {"max_rounds", "max_rounds", &CampaignInfo::max_rounds, 0, 100000},
      {"plateau", "plateau", &CampaignInfo::plateau, 0, 1},
      {"optimiser_params", "optimiser_params", &CampaignInfo::optimiser_params},
      {"try_optimiser_params", "try_optimiser_params", &CampaignInfo::try_optimiser_params},
      {"spot_check_fraction", "spot_check_fraction", &CampaignInfo::spot_check_fraction, 0, 1, false},
      {"bridge_rounds", "bridge_rounds", &CampaignInfo::bridge_rounds, 0, 1000, false},
  }};
  return fields;
}

}  // namespace strider::store
