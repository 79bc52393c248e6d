// Structural checks of a model: one trunk, two complete legs, a joint tree
// hanging from the trunk (trunk -> thigh -> shank -> foot on each side),
// mirrored muscles attached to their own leg, a contact on every foot.
#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "common/model/model_draft.hpp"

namespace strider::model_detail {

namespace {

const char* side_word(Side s) { return s == Side::kLeft ? "left" : s == Side::kRight ? "right" : "no"; }
const char* role_word(SegmentRole r) {
  switch (r) {
    case SegmentRole::kTrunk: return "trunk";
    case SegmentRole::kThigh: return "thigh";
    case SegmentRole::kShank: return "shank";
    case SegmentRole::kFoot: return "foot";
  }
  return "?";
}
std::string at_line(const SourceItem& item) { return item.label + " (line " + std::to_string(item.line) + ")"; }
bool all_ok(const std::vector<SourceItem>& items) {
  return std::all_of(items.begin(), items.end(), [](const SourceItem& i) { return i.structure_ok; });
}

// Returns true if the trunk and both legs are complete and unique.
bool check_segments(ModelDraft& d) {
  const auto& segs = d.model.segments;
  const std::size_t errors_before = d.diagnostics.size();
  std::optional<std::size_t> trunk;
  // [side][role] first segment found
  std::map<std::pair<Side, SegmentRole>, std::size_t> first;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& s = segs[i];
    if (s.role == SegmentRole::kTrunk) {
      if (trunk) {
        d.error(d.segments[i], "role",
                "second trunk: " + at_line(d.segments[*trunk]) + " is the trunk; a model has exactly one");
      } else {
        trunk = i;
      }
      continue;
    }
    const auto [it, inserted] = first.emplace(std::make_pair(s.side, s.role), i);
    if (!inserted) {
      d.error(d.segments[i], "role",
              std::string("second ") + side_word(s.side) + " " + role_word(s.role) + ": " +
                  at_line(d.segments[it->second]) + " is the " + side_word(s.side) + " " + role_word(s.role));
    }
  }
  if (!trunk) d.error_at(d.root_line, "strider_model", "", "no segment has role 'trunk'; a model has exactly one");
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (const SegmentRole role : {SegmentRole::kThigh, SegmentRole::kShank, SegmentRole::kFoot}) {
      if (first.count({side, role}) == 0) {
        d.error_at(d.root_line, "strider_model", "",
                   std::string("the ") + side_word(side) + " leg has no " + role_word(role));
      }
    }
  }
  if (trunk) d.model.trunk = SegmentIndex(*trunk);
  return d.diagnostics.size() == errors_before;
}

// Each non-trunk segment is the child of exactly one joint and reaches the
// trunk through its parents; then each leg is the chain trunk-thigh-shank-foot.
void check_joints(ModelDraft& d) {
  const auto& segs = d.model.segments;
  const auto& joints = d.model.joints;
  const std::size_t trunk = d.model.trunk.value;
  const std::size_t errors_before = d.diagnostics.size();
  std::vector<std::optional<std::size_t>> parent_joint(segs.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const std::size_t child = joints[j].child.value;
    if (joints[j].parent == joints[j].child) {
      d.error(d.joints[j], "child", "parent and child are the same segment");
    } else if (child == trunk) {
      d.error(d.joints[j], "child", "the trunk cannot be a joint's child");
    } else if (parent_joint[child]) {
      d.error(d.joints[j], "child",
              "segment '" + segs[child].name + "' is already the child of " + at_line(d.joints[*parent_joint[child]]));
    } else {
      parent_joint[child] = j;
    }
  }
  for (std::size_t s = 0; s < segs.size(); ++s) {
    if (s != trunk && !parent_joint[s]) d.error(d.segments[s], "", "not the child of any joint");
  }
  if (d.diagnostics.size() != errors_before) return;
  // Every segment has one parent now, so walking up either reaches the trunk
  // or goes round a cycle (at most segs.size() steps).
  for (std::size_t s = 0; s < segs.size(); ++s) {
    std::size_t at = s;
    std::size_t steps = 0;
    while (at != trunk && steps <= segs.size()) {
      at = joints[*parent_joint[at]].parent.value;
      ++steps;
    }
    if (at != trunk) d.error(d.segments[s], "", "not connected to the trunk: its joints form a cycle");
  }
  if (d.diagnostics.size() != errors_before) return;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Segment& child = segs[joints[j].child.value];
    const Segment& parent = segs[joints[j].parent.value];
    SegmentRole want = SegmentRole::kTrunk;
    if (child.role == SegmentRole::kShank) want = SegmentRole::kThigh;
    if (child.role == SegmentRole::kFoot) want = SegmentRole::kShank;
    const bool ok = parent.role == want && (want == SegmentRole::kTrunk || parent.side == child.side);
    if (!ok) {
      const std::string wanted = want == SegmentRole::kTrunk
                                     ? std::string("the trunk")
                                     : std::string("the ") + side_word(child.side) + " " + role_word(want);
      d.error(d.joints[j], "parent",
              std::string("a ") + side_word(child.side) + " " + role_word(child.role) + " must hang from " +
                  wanted + ", not from segment '" + parent.name + "'");
    }
  }
}

void check_attachment(ModelDraft& d, const SourceItem& item, const char* attribute, Side muscle_side,
                      SegmentIndex segment, const char* what) {
  const Segment& s = d.model.segments[segment.value];
  if (s.role == SegmentRole::kTrunk || s.side == muscle_side) return;
  d.error(item, attribute,
          "segment '" + s.name + "' is on the " + side_word(s.side) + " leg; a " + side_word(muscle_side) + " muscle's " +
              what + " is on the trunk or the " + side_word(muscle_side) + " leg");
}

void check_muscles(ModelDraft& d, bool segments_ok) {
  auto& muscles = d.model.muscles;
  std::map<std::pair<std::string, Side>, std::size_t> by_group;
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    const auto [it, inserted] = by_group.emplace(std::make_pair(muscles[i].group, muscles[i].side), i);
    if (!inserted) {
      d.error(d.muscles[i], "group",
              std::string("second ") + side_word(muscles[i].side) + " muscle in group '" + muscles[i].group +
                  "': " + at_line(d.muscles[it->second]) + " is already there");
    }
  }
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    Muscle& m = muscles[i];
    const Side other = m.side == Side::kLeft ? Side::kRight : Side::kLeft;
    const auto it = by_group.find({m.group, other});
    if (it == by_group.end()) {
      d.error(d.muscles[i], "group",
              "no mirror: group '" + m.group + "' has no " + side_word(other) + " muscle");
    } else {
      m.mirror = MuscleIndex(it->second);
    }
    if (!segments_ok) continue;
    check_attachment(d, d.muscles[i], "origin_segment", m.side, m.origin.segment, "origin");
    check_attachment(d, d.muscles[i], "insertion_segment", m.side, m.insertion.segment, "insertion");
    if (m.origin.segment == m.insertion.segment) {
      d.error(d.muscles[i], "insertion_segment", "origin and insertion are on the same segment");
    }
    if (m.wrap) check_attachment(d, d.wraps[i], "segment", m.side, m.wrap->segment, "wrap cylinder");
  }
}

void check_contacts(ModelDraft& d) {
  const auto& segs = d.model.segments;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    if (segs[s].role != SegmentRole::kFoot) continue;
    const bool has_contact = std::any_of(d.model.contacts.begin(), d.model.contacts.end(),
                                         [&](const Contact& c) { return c.segment.value == s; });
    if (!has_contact) d.error(d.segments[s], "", "foot has no contact");
  }
}

}  // namespace

void check_structure(ModelDraft& d) {
  // Each check runs only on data that was read correctly, so one typo does
  // not cascade into a page of follow-on errors.
  const bool segments_ok = all_ok(d.segments) && check_segments(d);
  if (segments_ok && all_ok(d.joints)) check_joints(d);
  if (all_ok(d.muscles) && all_ok(d.wraps)) check_muscles(d, segments_ok);
  if (segments_ok && all_ok(d.contacts)) check_contacts(d);
}

}  // namespace strider::model_detail
