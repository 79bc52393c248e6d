#pragma once
// Gait morphing (the method's second phase): the next run starts where a
// gait is at the end of a whole cycle, not from the start-pose rules. The
// morphed model is the same model file with a <start_state> taken from the
// gait at the end of its last whole cycle within the time limit (the state
// and phase where its cycle begins again), so it has its own hash, clients
// fetch it like any model and `strider simulate` runs it.
#include <string>

#include "common/core/result.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model.hpp"

namespace strider::sim {

struct MorphedModel {
  CompiledModel model;
  std::size_t cycle = 0;     // the whole cycle whose end is the new start
  double time_s = 0;         // when, in the gait's run
  double distance_m = 0;     // the gait's distance over its whole run
  std::string skipped;       // the later cycle ends passed over and why, or empty
};

// Fails, naming why, if the genome is invalid for the model or the gait
// falls or diverges within the time limit, or has fewer than cycles_back + 1
// whole cycles whose end is a valid start. cycles_back > 0 takes the state
// that many such cycle ends before the last one (an earlier, usually
// slower, point of the same gait). A cycle end whose state is not a valid
// start (a joint drifted apart beyond the loader's tolerance, a foot too
// deep in the ground) is skipped and named in the provenance note. The
// state's x positions are shifted so the trunk starts at x = 0 (the ground
// is flat). genome_label names the genome in the provenance note.
Result<MorphedModel> morph_model(const CompiledModel& model, const genome::Genome& genes,
                                 const std::string& genome_label, std::size_t cycles_back = 0);

}  // namespace strider::sim
