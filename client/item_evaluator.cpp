#include "client/item_evaluator.hpp"

#include <cmath>
#include <span>

#include "common/core/exact_number.hpp"
#include "common/core/reported_metrics.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::client {
namespace {

std::string individual(std::uint64_t id) { return "individual " + std::to_string(id); }

// The name of the first non-finite number of the item, or empty.
std::string first_non_finite(const protocol::ResultItem& r) {
#define STRIDER_METRIC_ENTRY(name) {#name, r.name},
  const std::pair<const char*, double> fields[] = {{"fitness", r.fitness},
                                                   STRIDER_REPORTED_METRICS(STRIDER_METRIC_ENTRY)};
#undef STRIDER_METRIC_ENTRY
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) return std::string(name) + " is " + (std::isnan(v) ? "NaN" : "infinite");
  return {};
}

protocol::ResultItem evaluate_objective(const CachedModel& model, const protocol::LeaseItem& item) {
  static const std::vector<opt::GeneBound> bounds = opt::synthetic_genome_bounds();
  for (std::size_t i = 0; i < item.genome.size(); ++i) {
    const double g = item.genome[i];
    if (!(g >= bounds[i].lo && g <= bounds[i].hi))
      return error_item(item.individual_id,
                        individual(item.individual_id) + ": gene " + std::to_string(i) + " = " +
                            exact_number(g) + " is outside [" + exact_number(bounds[i].lo) +
                            ", " + exact_number(bounds[i].hi) + "] of " + model.name);
  }
  protocol::ResultItem r;
  r.individual_id = item.individual_id;
  r.fitness = model.objective->fitness(item.genome);
  return r;
}

protocol::ResultItem evaluate_simulation(const CachedModel& model, const protocol::LeaseItem& item) {
  const auto result = sim::evaluate(*model.model, item.genome, {}, individual(item.individual_id));
  if (!result.ok()) {
    std::string text;
    for (const Diagnostic& d : result.errors()) text += (text.empty() ? "" : "; ") + d.str();
    return error_item(item.individual_id, std::move(text));
  }
  const sim::EvaluationResult& e = result.value();
  protocol::ResultItem r;
  r.individual_id = item.individual_id;
  r.fitness = e.fitness;
  r.fell = e.fell;
#define STRIDER_COPY_METRIC(name) r.name = e.name;
  STRIDER_REPORTED_METRICS(STRIDER_COPY_METRIC)
#undef STRIDER_COPY_METRIC
  r.fall_time_s = e.fell ? e.fall_time_s : e.duration_s;
  if (e.diverged) {
    r.status = protocol::EvaluationStatus::kDiverged;
    r.error_text = "the simulation diverged: " + e.diverged_reason;
  }
  return r;
}

}  // namespace

protocol::ResultItem error_item(std::uint64_t individual_id, std::string text) {
  if (text.empty()) text = "evaluation failed";
  if (text.size() > protocol::kMaxTextBytes) {
    std::size_t cut = protocol::kMaxTextBytes;
    // Back up over UTF-8 continuation bytes so the cut lands on a boundary.
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    text.resize(cut);
  }
  protocol::ResultItem r;
  r.individual_id = individual_id;
  r.status = protocol::EvaluationStatus::kError;
  r.error_text = std::move(text);
  return r;
}

protocol::ResultItem evaluate_lease_item(const CachedModel& model, const protocol::LeaseItem& item) {
  if (item.genome.size() != model.gene_count)
    return error_item(item.individual_id,
                      "genome of " + individual(item.individual_id) + " has " +
                          std::to_string(item.genome.size()) + " genes; " + model.name + " needs " +
                          std::to_string(model.gene_count));
  protocol::ResultItem r = model.objective ? evaluate_objective(model, item) : evaluate_simulation(model, item);
  if (const std::string bad = first_non_finite(r); !bad.empty())
    return error_item(item.individual_id, "evaluation of " + individual(item.individual_id) + " gave a non-finite number: " + bad);
  return r;
}

}  // namespace strider::client
