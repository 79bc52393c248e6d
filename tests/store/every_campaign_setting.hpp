#pragma once
// A campaign whose every declared setting (server/store/campaign_fields.hpp),
// state and morphing optimiser differ from CampaignInfo's defaults: what the
// store's and the record's round-trip tests send through.
#include "server/store/store_types.hpp"

namespace strider::store::testing {

inline CampaignInfo every_setting_changed() {
  CampaignInfo c;
  c.name = "every setting";
  c.model_hash = "h0";
  c.state = CampaignState::done;
  c.phase = 2;
  c.seed = 1234567890123ull;
  c.optimiser_kind = "cmaes";
  c.optimiser_params = "population_size = 16\n";
  c.try_optimiser_params = "population_size = 32\n";
  c.morph_optimiser = CampaignInfo::OptimiserSpec{"ga", "population_size = 50\n"};
  c.max_tries = 7;
  c.spot_check_fraction = 0.25;
  c.min_rounds = 3;
  c.max_rounds = 9;
  c.plateau = 0.125;
  c.bridge_rounds = 6;
  c.outcome = "plateau";
  return c;
}

}  // namespace strider::store::testing
