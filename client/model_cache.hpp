#pragma once
// Models by content hash, in memory, each compiled once. A model text
// "objective:NAME" stands for a synthetic objective (common/objective):
// those runs travel like models, and the client evaluates the objective
// instead of simulating. A text that fails to compile is remembered too,
// so a bad model costs one compilation, not one per lease.
// Used from the network thread only; entries are immutable and shared with
// the simulation threads.
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/core/result.hpp"
#include "common/model/model.hpp"
#include "common/objective/synthetic_objective.hpp"

namespace strider::client {

inline constexpr std::string_view kObjectivePrefix = "objective:";

struct CachedModel {
  std::string hash;  // 64 lowercase hex digits, SHA-256 of the text
  std::string name;  // "model 'test-biped'" or "objective 'sphere'", for messages
  std::optional<CompiledModel> model;               // a simulation, or
  std::optional<opt::SyntheticObjective> objective;  // a synthetic objective
  std::size_t gene_count = 0;
  // The model's text (simulations only; empty for an objective): an
  // evaluation child that lacks the model compiles it from this once.
  std::string text;
};

class ModelCache {
 public:
  // The entry for `hash`, or nullptr when the text has not been added (or
  // failed to compile).
  std::shared_ptr<const CachedModel> find(const std::string& hash) const;

  // Compiles `text` (whose SHA-256 the protocol decoder has checked against
  // `hash`) unless `hash` is already known; returns the entry or the
  // compile diagnostics, both remembered for later calls.
  Result<std::shared_ptr<const CachedModel>> add(const std::string& hash, std::string_view text);

  // The diagnostics of a text that failed to compile, or nullptr.
  const Diagnostics* failure(const std::string& hash) const;

  std::size_t size() const { return models_.size(); }
  // Texts compiled so far (tests check a model is compiled once).
  std::size_t compilations() const { return compilations_; }

 private:
  std::map<std::string, std::shared_ptr<const CachedModel>> models_;
  std::map<std::string, Diagnostics> failures_;
  std::size_t compilations_ = 0;
};

}  // namespace strider::client
