#pragma once
// The model while it is being compiled: the CompiledModel filled in so far,
// where each item came from in the file (for diagnostics), and whether the
// fields the structural checks need were read correctly. Internal to
// strider_model.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/core/diagnostic.hpp"
#include "common/model/model.hpp"

namespace strider::model_detail {

struct SourceItem {
  std::string label;  // "segment 'thigh_left'"
  int line = 0;       // of the element
  std::vector<std::pair<std::string, int>> attribute_lines;
  // The fields the structural checks use (role, side, group, references)
  // were read and resolved.
  bool structure_ok = true;

  int attribute_line(std::string_view attribute) const {
    for (const auto& [name, l] : attribute_lines) {
      if (name == attribute) return l;
    }
    return line;
  }
};

// <start_state> as read, before its names are resolved (compile_start_state).
struct StartStateDraft {
  SourceItem item{"start_state", 0, {}, true};
  int line = 0;
  double phase = 0;
  struct Body { SourceItem item; std::string segment; BodyStart state; };
  struct Muscle { SourceItem item; std::string muscle; MuscleStart state; };
  std::vector<Body> bodies;
  std::vector<Muscle> muscles;
};

struct ModelDraft {
  CompiledModel model;
  std::string file;
  int root_line = 0;
  int start_line = 0;
  int fall_line = 0;
  // The singletons, for the plausibility checks' diagnostics.
  SourceItem world{"world", 0, {}, true}, genome{"genome", 0, {}, true}, start{"start", 0, {}, true},
      evaluation{"evaluation", 0, {}, true};
  std::vector<SourceItem> segments, joints, muscles, contacts;  // parallel to model's vectors
  std::vector<SourceItem> wraps;  // parallel to muscles; empty label when a muscle has none
  std::optional<StartStateDraft> start_state;
  Diagnostics diagnostics;

  void error(const SourceItem& item, std::string_view attribute, std::string message) {
    diagnostics.push_back(Diagnostic{file, attribute.empty() ? item.line : item.attribute_line(attribute),
                                     item.label, std::string(attribute), std::move(message)});
  }
  void error_at(int line, std::string element, std::string attribute, std::string message) {
    diagnostics.push_back(Diagnostic{file, line, std::move(element), std::move(attribute), std::move(message)});
  }
};

// Checks trunk, legs, joint tree, muscle mirrors and contacts; sets
// model.trunk and each muscle's mirror. Reports into draft.diagnostics.
void check_structure(ModelDraft& draft);

// Derived values and the initial state (docs/model-format.md, "Starting
// conditions", or the explicit <start_state>). Precondition: draft has no
// diagnostics (structure valid). May report start states that cannot run
// (hip not above the ground, a contact below it, trunk already below the
// fall height, joints pulled apart, a body or muscle missing).
void compile_start_state(ModelDraft& draft);

// The physical plausibility limits (common/model/plausibility_limits.hpp,
// docs/model-format.md "Plausibility limits"). Precondition: the model
// compiled without diagnostics (totals and start state set).
void check_plausibility(ModelDraft& draft);

}  // namespace strider::model_detail
