#include "server/coordinator/run_coordinator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/core/exact_number.hpp"
#include "common/core/reported_metrics.hpp"
#include "common/core/sha256.hpp"
#include "server/coordinator/spot_check_draw.hpp"
#include "server/coordinator/verification_vote.hpp"
#include "server/coordinator/wire_ids.hpp"

namespace strider::server {
namespace {

Diagnostic run_error(std::int64_t run, std::string message) {
  return Diagnostic{"server", 0, "run " + std::to_string(run), "", std::move(message)};
}

std::int64_t wall_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

RunCoordinator::RunCoordinator(store::Store& store, RunOptions options, RunHooks hooks)
    : store_(store), options_(options), hooks_(std::move(hooks)), table_(options.lease_duration),
      straggler_(options.min_straggler_age) {}

Result<std::unique_ptr<RunCoordinator>> RunCoordinator::load(store::Store& store, store::StoreReader& reader,
                                                             std::int64_t run, RunOptions options, RunHooks hooks,
                                                             Clock::time_point now) {
  using R = Result<std::unique_ptr<RunCoordinator>>;
  if (run <= 0 || static_cast<std::uint64_t>(run) > kMaxRun)
    return R::failure(run_error(run, "run id does not fit the 23 bits of a wire id"));
  auto info = reader.run_info(run);
  if (!info.ok()) return info.errors();
  std::unique_ptr<RunCoordinator> rc(new RunCoordinator(store, options, std::move(hooks)));
  rc->run_ = run;
  if (info->objective) {
    rc->model_text_ = "objective:" + *info->objective;
    rc->model_hash_ = sha256_hex(rc->model_text_);
  } else if (info->model_hash) {
    auto xml = reader.model_xml(*info->model_hash);
    if (!xml.ok()) return xml.errors();
    if (!xml.value()) return R::failure(run_error(run, "model " + *info->model_hash + " is not in the database"));
    rc->model_hash_ = *info->model_hash;
    rc->model_text_ = std::move(*xml.value());
  } else {
    return R::failure(run_error(run, "has neither a model nor an objective"));
  }
  rc->seed_ = info->seed;
  rc->spot_check_fraction_ = info->spot_check_fraction;
  auto point = reader.resume_point(run);
  if (!point.ok()) return point.errors();
  std::vector<store::StoredResult> results;
  for (std::size_t k = 0; k < point->results.size(); ++k)
    results.push_back({point->results[k].first, point->results[k].second, point->evaluated_by[k], point->verified[k]});
  if (auto adopted = rc->adopt_generation(point->optimiser_state, results, 0); !adopted.ok()) return adopted.errors();
  const opt::Optimizer& o = *rc->optimizer_;
  if (o.generation() != point->generation)
    return R::failure(run_error(run, "saved optimiser is at generation " + std::to_string(o.generation()) +
                                         ", run row says " + std::to_string(point->generation)));
  if (static_cast<std::uint64_t>(o.generation()) > kMaxGeneration || o.ask().size() > kMaxIndex + 1)
    return R::failure(run_error(run, "generation or population does not fit a wire id"));
  // Lease ids continue after the highest one stored for this run.
  const auto lo = static_cast<std::int64_t>(first_lease_id(run));
  auto max_id = reader.max_lease_id(lo, lo + static_cast<std::int64_t>(kLeaseCounterMask) - 1);
  if (!max_id.ok()) return max_id.errors();
  rc->table_ = sched::LeaseTable(options.lease_duration,
                                 max_id.value() ? static_cast<std::uint64_t>(*max_id.value()) + 1 : first_lease_id(run));
  rc->next_side_id_ = kSideBit | (static_cast<std::uint64_t>(run) << kRunShift) |
                      (static_cast<std::uint64_t>(wall_ms()) & (kLeaseCounterMask >> 1));
  rc->recover_leases(store.recovery().leases, now);
  rc->enqueue_pending();
  rc->recover_candidate_best(point.value());
  if (info->state == store::RunState::pending)
    store.set_run_state(run, store::RunState::running, rc->watch("its state 'running'"));
  return rc;
}

void RunCoordinator::recover_leases(const std::vector<store::LeaseRecord>& outstanding, Clock::time_point now) {
  const opt::Optimizer& o = *optimizer_;
  for (const store::LeaseRecord& l : outstanding) {
    if (l.run != run_ || l.generation != o.generation()) continue;
    LeaseMeta meta{l.client, l.generation, {}, now, 0, true};
    std::vector<sched::WorkItem> items;
    for (int index : l.indices) {
      if (index < 0 || static_cast<std::size_t>(index) >= o.ask().size()) continue;
      const auto i = static_cast<std::size_t>(index);
      const std::uint64_t id = encode_individual({run_, o.generation(), index, false});
      meta.items.push_back(id);
      item_lease_[i] = static_cast<std::uint64_t>(l.id);
      if (!o.ask()[i].fitness) items.push_back({id, static_cast<std::uint64_t>(run_), model_hash_, o.ask()[i].genes, 0});
    }
    std::sort(meta.items.begin(), meta.items.end());
    table_.restore_expired_lease(static_cast<std::uint64_t>(l.id), static_cast<sched::ClientId>(l.client),
                                 std::move(items));
    leases_.emplace(static_cast<std::uint64_t>(l.id), std::move(meta));
  }
}

void RunCoordinator::recover_candidate_best(const store::ResumePoint& point) {
  if (!running_best_ || (best_before_generation_ && running_best_->first <= *best_before_generation_)) return;
  const int index = running_best_->second;
  const auto k = std::find_if(point.results.begin(), point.results.end(),
                              [&](const auto& r) { return r.first == index; }) - point.results.begin();
  Verification v;
  v.generation = optimizer_->generation();
  v.index = index;
  v.genes = optimizer_->ask()[static_cast<std::size_t>(index)].genes;
  v.claimed = running_best_->first;
  v.evaluator = evaluator_[static_cast<std::size_t>(index)];
  v.settled = v.verified = point.verified[static_cast<std::size_t>(k)];
  verifications_.push_back(std::move(v));
}

store::Status RunCoordinator::adopt_generation(const std::vector<std::uint8_t>& state,
                                               const std::vector<store::StoredResult>& results,
                                               std::int64_t skip_client) {
  // Built aside and swapped in whole: on any error the run is left as it was.
  auto restored = opt::Optimizer::restore(state);
  if (!restored.ok()) return restored.errors();
  std::unique_ptr<opt::Optimizer> o = std::move(restored).value();
  std::optional<double> best_before;
  if (auto b = o->best()) best_before = b->fitness;
  const std::size_t n = o->ask().size();
  std::vector<std::optional<double>> fitness(n);
  std::vector<std::int64_t> evaluator(n, 0);
  std::vector<char> verified(n, 0);
  std::optional<std::pair<double, int>> running_best;
  for (const store::StoredResult& r : results) {
    if (skip_client != 0 && r.evaluated_by == skip_client && !r.verified) continue;
    if (auto t = o->tell(r.index, r.fitness); !t.ok()) return t.errors();
    const auto i = static_cast<std::size_t>(r.index);
    fitness[i] = r.fitness;
    evaluator[i] = r.evaluated_by.value_or(0);
    verified[i] = r.verified;
    if (!running_best || r.fitness > running_best->first) running_best = {r.fitness, r.index};
  }
  optimizer_ = std::move(o);
  generation_start_state_ = state;
  best_before_generation_ = best_before;
  fitness_ = std::move(fitness);
  evaluator_ = std::move(evaluator);
  verified_ = std::move(verified);
  item_lease_.assign(n, 0);
  running_best_ = running_best;
  return store::Ok{};
}

store::Store::Completion RunCoordinator::watch(std::string what) const {
  auto failed = write_failed_;
  auto post = hooks_.post;
  auto log_sink = hooks_.log;
  const std::int64_t run = run_;
  return [failed, post, log_sink, run, what = std::move(what)](const store::WriteResult& w) {
    if (w.ok() || !post) return;
    std::string why = to_string(w.errors());
    while (!why.empty() && why.back() == '\n') why.pop_back();
    const std::string text = "run " + std::to_string(run) + ": " + what +
                             " could not be stored; no more work is handed out for this run until it is loaded "
                             "again (pause and resume it): " + why;
    post([failed, log_sink, text] {
      if (!*failed && log_sink) log_sink(text);
      *failed = true;
    });
  };
}

void RunCoordinator::enqueue_pending() {
  const auto& pop = optimizer_->ask();
  for (const opt::Candidate& c : pop) {
    if (c.fitness) continue;
    table_.enqueue({encode_individual({run_, optimizer_->generation(), c.index, false}), static_cast<std::uint64_t>(run_),
                    model_hash_, c.genes, 0});
  }
}

protocol::WorkLease RunCoordinator::make_lease(std::uint64_t id, std::vector<protocol::LeaseItem> items) const {
  protocol::WorkLease w;
  w.lease_id = id;
  w.deadline_ms = static_cast<std::uint32_t>(std::max<std::int64_t>(1, options_.lease_duration.count()));
  w.model_hash = model_hash_;
  w.items = std::move(items);
  return w;
}

std::optional<protocol::WorkLease> RunCoordinator::issue(std::int64_t client, std::size_t max_items,
                                                         Clock::time_point now) {
  if (finishing_ || advancing_ || *write_failed_) return std::nullopt;
  auto lease = table_.issue(static_cast<sched::ClientId>(client), max_items, now);
  if (!lease) return std::nullopt;
  LeaseMeta meta{client, optimizer_->generation(), {}, now, lease->items.size(), false};
  store::LeaseRecord record{static_cast<std::int64_t>(lease->id), run_, client, optimizer_->generation(), {},
                            wall_ms() + options_.lease_duration.count()};
  std::vector<protocol::LeaseItem> items;
  items.reserve(lease->items.size());
  for (sched::WorkItem& item : lease->items) {
    const int index = decode_individual(item.id).index;
    meta.items.push_back(item.id);
    record.indices.push_back(index);
    item_lease_[static_cast<std::size_t>(index)] = lease->id;
    issue_order_.emplace_back(index, now);
    items.push_back({item.id, std::move(item.genome)});
  }
  std::sort(meta.items.begin(), meta.items.end());
  leases_.emplace(lease->id, std::move(meta));
  store_.record_lease(std::move(record), watch("lease " + std::to_string(lease->id)));
  return make_lease(lease->id, std::move(items));
}

std::optional<protocol::WorkLease> RunCoordinator::issue_duplicates(std::int64_t client, std::size_t max_items,
                                                                    Clock::time_point now) {
  // Called only when issue() found the queue empty.
  if (!options_.duplicate_stragglers || finishing_ || advancing_ || *write_failed_) return std::nullopt;
  std::vector<protocol::LeaseItem> items;
  std::vector<std::uint64_t> ids;
  std::size_t k = 0;
  while (k < issue_order_.size() && items.size() < max_items) {
    const auto [index, issued] = issue_order_[k];
    const std::uint64_t id = encode_individual({run_, optimizer_->generation(), index, false});
    if (fitness_[static_cast<std::size_t>(index)] || table_.is_finished(id)) {
      if (k == 0) issue_order_.pop_front(); else ++k;
      continue;
    }
    auto holder = leases_.find(item_lease_[static_cast<std::size_t>(index)]);
    const std::int64_t holder_client = holder == leases_.end() ? 0 : holder->second.client;
    const bool gone = holder_client != 0 && !hooks_.is_connected(holder_client);
    if (!straggler_.is_straggler(issued, now, gone)) break;  // entries behind it are younger
    if (holder_client == client || duplicated_.count(index)) {
      ++k;
      continue;
    }
    duplicated_.insert(index);
    ids.push_back(id);
    items.push_back({id, optimizer_->ask()[static_cast<std::size_t>(index)].genes});
    ++k;
  }
  if (items.empty()) return std::nullopt;
  const std::uint64_t lease = next_side_id_++;
  std::sort(ids.begin(), ids.end());
  side_leases_[lease] = SideLease{client, SideKind::duplicate, now + options_.lease_duration, std::move(ids)};
  log(name() + ": duplicate lease " + std::to_string(lease) + " of " + std::to_string(items.size()) +
      " straggling genome(s) to client " + std::to_string(client));
  return make_lease(lease, std::move(items));
}

std::optional<protocol::WorkLease> RunCoordinator::issue_verification(std::int64_t client, std::size_t max_items,
                                                                      Clock::time_point now) {
  if (finishing_ || *write_failed_) return std::nullopt;
  std::vector<Verification*> picked;
  // Candidate bests first (they hold the generation back), then spot checks.
  for (bool spot : {false, true}) {
    for (Verification& v : verifications_) {
      if (picked.size() >= max_items) break;
      if (v.spot != spot || v.settled || v.side_lease != 0 || v.evaluator == client) continue;
      if (std::any_of(v.votes.begin(), v.votes.end(), [&](const auto& p) { return p.first == client; })) continue;
      picked.push_back(&v);
    }
  }
  if (picked.empty()) return std::nullopt;
  const std::uint64_t lease = next_side_id_++;
  std::vector<protocol::LeaseItem> items;
  std::vector<std::uint64_t> ids;
  for (Verification* v : picked) {
    const std::uint64_t id = encode_individual({run_, v->generation, v->index, true});
    v->side_lease = lease;
    ids.push_back(id);
    items.push_back({id, v->genes});
  }
  std::sort(ids.begin(), ids.end());
  side_leases_[lease] = SideLease{client, SideKind::verification, now + options_.lease_duration, std::move(ids)};
  return make_lease(lease, std::move(items));
}

bool RunCoordinator::heartbeat(std::uint64_t lease, std::int64_t client, Clock::time_point now) {
  if (is_side_lease(lease)) {
    auto it = side_leases_.find(lease);
    if (it == side_leases_.end() || it->second.client != client) return false;
    it->second.deadline = now + options_.lease_duration;
    return true;
  }
  return table_.heartbeat(lease, static_cast<sched::ClientId>(client), now);
}

BatchOutcome RunCoordinator::accept(std::int64_t client, const protocol::ResultBatch& batch, Clock::time_point now) {
  BatchOutcome out;
  const std::uint64_t L = batch.lease_id;
  const std::string lease_name = "lease " + std::to_string(L);
  const std::vector<std::uint64_t>* lease_items = nullptr;
  std::int64_t owner = 0;
  SideLease* side = nullptr;
  LeaseMeta* meta = nullptr;
  if (is_side_lease(L)) {
    auto it = side_leases_.find(L);
    if (it != side_leases_.end()) {
      side = &it->second;
      lease_items = &side->items;
      owner = side->client;
    }
  } else {
    auto it = leases_.find(L);
    if (it != leases_.end()) {
      meta = &it->second;
      lease_items = &meta->items;
      owner = meta->client;
    }
  }
  if (!lease_items) {
    // A lease of a generation already completed (its results were durable
    // before the generation could advance): a resend, acknowledged again.
    const bool past = !is_side_lease(L) && (L & kLeaseCounterMask) < (table_.next_lease_id() & kLeaseCounterMask) &&
                      std::all_of(batch.items.begin(), batch.items.end(), [&](const protocol::ResultItem& r) {
                        const IndividualKey k = decode_individual(r.individual_id);
                        return !k.verification && k.run == run_ && k.generation < optimizer_->generation();
                      });
    if (past) {
      for (const auto& r : batch.items) out.ack_ids.push_back(r.individual_id);
      return out;
    }
    out.reject = "unknown lease " + std::to_string(L);
    return out;
  }
  if (owner != client) {
    out.reject = lease_name + " belongs to another client";
    return out;
  }
  if (batch.model_hash != model_hash_) {
    out.reject = "model hash " + batch.model_hash + " does not match the model of " + lease_name + " (" + model_hash_ + ")";
    return out;
  }
  if (batch.items.size() > lease_items->size()) {
    out.reject = "ResultBatch has " + std::to_string(batch.items.size()) + " results but " + lease_name + " holds " +
                 std::to_string(lease_items->size()) + " genome(s)";
    return out;
  }
  const bool verification_lease = side && side->kind == SideKind::verification;
  std::vector<std::uint64_t> seen;
  seen.reserve(batch.items.size());
  for (const auto& r : batch.items) {
    if (!std::binary_search(lease_items->begin(), lease_items->end(), r.individual_id)) {
      out.reject = "individual " + std::to_string(r.individual_id) + " is not part of " + lease_name;
      return out;
    }
    seen.push_back(r.individual_id);
  }
  std::sort(seen.begin(), seen.end());
  if (auto d = std::adjacent_find(seen.begin(), seen.end()); d != seen.end()) {
    out.reject = "individual " + std::to_string(*d) + " appears twice in the ResultBatch for " + lease_name;
    return out;
  }

  for (const auto& r : batch.items) {
    out.ack_ids.push_back(r.individual_id);
    const IndividualKey key = decode_individual(r.individual_id);
    if (verification_lease) {
      Verification* v = find_verification(key.generation, key.index);
      if (v && !v->settled && v->side_lease == L) vote(*v, client, r.fitness);
      continue;
    }
    const auto index = static_cast<std::size_t>(key.index);
    if (fitness_[index]) continue;  // told already: a resend or the loser of a duplicate
    if (r.status == protocol::EvaluationStatus::kError) {
      // Not recorded; the genome goes out again when the lease expires.
      log(name() + ": client " + std::to_string(client) + " could not evaluate individual " +
          std::to_string(r.individual_id) + ": " + r.error_text);
      continue;
    }
    // A duplicate completes the genome in the regular lease that holds it.
    std::uint64_t via = L;
    std::int64_t via_client = client;
    LeaseMeta* via_meta = meta;
    if (side) {
      via = item_lease_[index];
      auto h = leases_.find(via);
      if (h == leases_.end()) continue;
      via_meta = &h->second;
      via_client = h->second.client;
    }
    const auto verdict = table_.complete(via, static_cast<sched::ClientId>(via_client), r.individual_id);
    if (verdict != sched::ResultVerdict::kAccepted) continue;  // a duplicate in flight
    store::EvaluationResult e;
    e.run = run_;
    e.generation = key.generation;
    e.index = key.index;
    e.fitness = r.fitness;
    e.metrics.fell = r.fell;
#define STRIDER_COPY_METRIC(name) e.metrics.name = r.name;
    STRIDER_REPORTED_METRICS(STRIDER_COPY_METRIC)
#undef STRIDER_COPY_METRIC
    e.client = client;
    out.record.push_back(std::move(e));
    if (via_meta) {
      straggler_.observe_turnaround(now - via_meta->issued);
      if (via_meta->remaining > 0 && --via_meta->remaining == 0) close_leases({via}, "completed");
    }
  }
  if (side) {
    // Once every genome of a side lease has an answer it is forgotten.
    bool all = true;
    for (std::uint64_t id : side->items) {
      const IndividualKey k = decode_individual(id);
      if (k.verification) {
        const Verification* v = find_verification(k.generation, k.index);
        if (v && !v->settled && v->side_lease == L) all = false;
      } else if (!table_.is_finished(id)) {
        all = false;
      }
    }
    if (all) side_leases_.erase(L);
  }
  if (liar_) {
    // Synchronously, before anything can advance: the flag discards the
    // liar's results of the current generation in every run.
    auto [liar, reason] = *std::exchange(liar_, std::nullopt);
    if (hooks_.flag) hooks_.flag(liar, reason);
  }
  if (verification_lease) try_advance();
  return out;
}

void RunCoordinator::on_recorded(const std::vector<store::EvaluationResult>& results) {
  for (const store::EvaluationResult& r : results) {
    if (r.generation != optimizer_->generation()) continue;
    const std::int64_t client = r.client.value_or(0);
    if (hooks_.is_flagged && hooks_.is_flagged(client)) {
      // Written before the flag; the store's discard resets it. Evaluate again.
      on_record_failed({r});
      continue;
    }
    tell(r.index, r.fitness, client);
  }
  try_advance();
}

void RunCoordinator::on_record_failed(const std::vector<store::EvaluationResult>& results) {
  for (const store::EvaluationResult& r : results) {
    if (r.generation != optimizer_->generation()) continue;
    const std::uint64_t id = encode_individual({run_, r.generation, r.index, false});
    table_.forget({id});
    table_.enqueue({id, static_cast<std::uint64_t>(run_), model_hash_,
                    optimizer_->ask()[static_cast<std::size_t>(r.index)].genes, 0});
  }
  if (hooks_.work_available) hooks_.work_available();
}

void RunCoordinator::tell(int index, double fitness, std::int64_t client) {
  const auto i = static_cast<std::size_t>(index);
  if (fitness_[i]) return;
  if (auto t = optimizer_->tell(index, fitness); !t.ok()) {
    log(name() + ": " + to_string(t.errors()));
    return;
  }
  fitness_[i] = fitness;
  evaluator_[i] = client;
  ++results_since_stats_;
  consider_candidate(index, fitness, client);
  draw_spot_check(index, fitness, client);
}

void RunCoordinator::draw_spot_check(int index, double fitness, std::int64_t client) {
  if (!hooks_.trust || client == 0) return;
  const int g = optimizer_->generation();
  if (!spot_check_drawn(seed_, g, index, hooks_.trust->check_rate(client, spot_check_fraction_))) return;
  if (Verification* v = find_verification(g, index)) {  // a candidate best already
    if (!v->settled && !v->spot) ++spot_checks_drawn_;
    v->spot = true;
    return;
  }
  const auto waiting = std::count_if(verifications_.begin(), verifications_.end(), [&](const Verification& v) {
    return v.spot && !v.settled && v.evaluator == client;
  });
  if (static_cast<std::size_t>(waiting) >= options_.max_pending_checks_per_client) return;
  verifications_.push_back(new_verification(index, fitness, client));
  verifications_.back().spot = true;
  ++spot_checks_drawn_;
  if (hooks_.work_available) hooks_.work_available();
}

bool RunCoordinator::spot_checks_pending() const {
  return std::any_of(verifications_.begin(), verifications_.end(),
                     [](const Verification& v) { return v.spot && !v.settled; });
}

void RunCoordinator::consider_candidate(int index, double fitness, std::int64_t client) {
  if (running_best_ && !(fitness > running_best_->first || (fitness == running_best_->first && index < running_best_->second)))
    return;
  running_best_ = {fitness, index};
  if (best_before_generation_ && !(fitness > *best_before_generation_)) return;
  // A new best of the run: re-evaluate it elsewhere. Superseded candidates
  // not yet out are dropped (the generation's best is what must be checked).
  const int g = optimizer_->generation();
  std::erase_if(verifications_,
                [&](const Verification& v) { return v.generation == g && !v.settled && v.side_lease == 0 && !v.spot; });
  verifications_.push_back(new_verification(index, fitness, client));
  if (hooks_.work_available) hooks_.work_available();
}

RunCoordinator::Verification RunCoordinator::new_verification(int index, double claimed, std::int64_t evaluator) const {
  Verification v;
  v.generation = optimizer_->generation();
  v.index = index;
  v.genes = optimizer_->ask()[static_cast<std::size_t>(index)].genes;
  v.claimed = claimed;
  v.evaluator = evaluator;
  return v;
}

RunCoordinator::Verification* RunCoordinator::find_verification(int generation, int index) {
  for (Verification& v : verifications_)
    if (v.generation == generation && v.index == index) return &v;
  return nullptr;
}

void RunCoordinator::vote(Verification& v, std::int64_t client, double fitness) {
  ++reevaluations_;
  v.votes.emplace_back(client, fitness);
  v.side_lease = 0;
  v.waiting_since = now();  // a mismatch waits for a third opinion
  const std::string who = name() + " generation " + std::to_string(v.generation) + " individual " + std::to_string(v.index);
  const VoteVerdict verdict = decide_vote(v.claimed, v.evaluator, v.votes);
  v.settled = verdict.settled();
  if (verdict.verified()) {
    v.verified = true;
    store_.mark_verified(run_, v.generation, v.index, client, watch("the verdict on " + who));
    if (hooks_.trust) hooks_.trust->passed(v.evaluator);
    if (v.generation == optimizer_->generation()) verified_[static_cast<std::size_t>(v.index)] = 1;
  }
  const auto [first, first_fitness] = v.votes[0];
  switch (verdict.outcome) {
    case VoteOutcome::kVerified:
      break;
    case VoteOutcome::kDisputed:
      if (hooks_.trust) {  // both are checked at every result until the dispute is forgotten
        hooks_.trust->disputed(v.evaluator);
        hooks_.trust->disputed(client);
      }
      log(who + ": client " + std::to_string(v.evaluator) + " reported fitness " + exact_number(v.claimed) + ", client " +
          std::to_string(client) + " reported " + exact_number(fitness) + "; asking a third client");
      if (hooks_.work_available) hooks_.work_available();
      break;
    case VoteOutcome::kFirstVerifierLied:
      // Flagged at the end of accept(), not while v is referenced.
      liar_ = {first, "fitness of " + who + " not reproduced: client " + std::to_string(first) + " reported " +
                          exact_number(first_fitness) + ", clients " + std::to_string(v.evaluator) + " and " +
                          std::to_string(client) + " reported " + exact_number(v.claimed)};
      break;
    case VoteOutcome::kEvaluatorLied:
      liar_ = {v.evaluator, "fitness of " + who + " not reproduced: client " + std::to_string(v.evaluator) + " reported " +
                                exact_number(v.claimed) + ", clients " + std::to_string(first) + " and " +
                                std::to_string(client) + " reported " + exact_number(fitness)};
      break;
    case VoteOutcome::kUndecided:
      log(who + ": three clients reported three different fitness values (" + exact_number(v.claimed) + ", " +
          exact_number(first_fitness) + ", " + exact_number(fitness) + "); left unverified");
      break;
  }
}

void RunCoordinator::try_advance() {
  if (advancing_ || finishing_ || !optimizer_->generation_complete()) return;
  const int g = optimizer_->generation();
  if (running_best_ && (!best_before_generation_ || running_best_->first > *best_before_generation_)) {
    const int index = running_best_->second;
    Verification* v = find_verification(g, index);
    if (!v) {
      Verification nv;
      nv.generation = g;
      nv.index = index;
      nv.genes = optimizer_->ask()[static_cast<std::size_t>(index)].genes;
      nv.claimed = running_best_->first;
      nv.evaluator = evaluator_[static_cast<std::size_t>(index)];
      verifications_.push_back(std::move(nv));
      v = &verifications_.back();
      if (hooks_.work_available) hooks_.work_available();
    }
    if (!v->settled && !v->released) {
      std::set<std::int64_t> excluded{v->evaluator};
      for (const auto& p : v->votes) excluded.insert(p.first);
      if (v->side_lease != 0) return;  // out with a verifier: wait for its answer (or its lease's expiry)
      // The wait is counted from when the generation first waits on it.
      if (v->waiting_since == Clock::time_point{}) v->waiting_since = now();
      const bool verifier = hooks_.verifier_available && hooks_.verifier_available(excluded);
      const bool waited_too_long = now() - v->waiting_since >= options_.verification_wait;
      if (verifier && !waited_too_long) return;  // wait for one to ask for work
      v->released = true;
      if (!v->spot) v->settled = true;  // a spot check still waits for a client
      log(name() + " generation " + std::to_string(g) + ": best individual " + std::to_string(index) + " (fitness " +
          exact_number(v->claimed) + ") left unverified: " +
          (verifier ? "no other client took the verification within " +
                          std::to_string(options_.verification_wait.count()) + " ms"
                    : std::string("no other client connected")));
    }
  }
  const opt::GenerationSummary summary = *optimizer_->summary();
  if (optimizer_->done()) {
    // A run finished on unchecked results can no longer be corrected: wait
    // for its spot checks, even with no other client connected yet (one may
    // come), but at most verification_wait once none is out.
    if (spot_checks_pending()) {
      if (finish_waiting_since_ == Clock::time_point{}) finish_waiting_since_ = now();
      const bool out = std::any_of(verifications_.begin(), verifications_.end(),
                                   [](const Verification& v) { return v.spot && !v.settled && v.side_lease != 0; });
      if (out || now() - finish_waiting_since_ < options_.verification_wait) return;
      const auto left = std::count_if(verifications_.begin(), verifications_.end(),
                                      [](const Verification& v) { return v.spot && !v.settled; });
      log(name() + ": " + std::to_string(left) + " spot check(s) left undone: no other client took them within " +
          std::to_string(options_.verification_wait.count()) + " ms");
    }
    finishing_ = true;
    std::vector<std::uint64_t> open;
    for (const auto& [id, m] : leases_) if (!m.closed) open.push_back(id);
    close_leases(std::move(open), "completed");
    const auto best = optimizer_->best();
    log(name() + ": done after generation " + std::to_string(g) + ", best fitness " + (best ? exact_number(best->fitness) : "-") +
        "; " + std::to_string(optimizer_->evaluations()) + " evaluations, " + std::to_string(reevaluations_) +
        " re-evaluations by other clients (" + std::to_string(spot_checks_drawn_) + " spot checks drawn)");
    auto post = hooks_.post;
    auto finished = hooks_.finished;
    auto log_sink = hooks_.log;
    const std::int64_t run = run_;
    store_.finish_run(run_, summary, *optimizer_, store::RunState::done,
                      [post, finished, log_sink, run, watched = watch("its end")](const store::WriteResult& w) {
                        watched(w);
                        post([finished, run] { if (finished) finished(run); });
                      });
    return;
  }
  const std::size_t old_population = optimizer_->ask().size();
  if (auto a = optimizer_->advance(); !a.ok()) {
    log(name() + ": " + to_string(a.errors()));
    return;
  }
  generation_start_state_ = optimizer_->save_state();  // kept for discarding a liar's results
  store_.advance_generation(run_, summary, *optimizer_, generation_start_state_,
                            watch("the advance to generation " + std::to_string(optimizer_->generation())));
  // Forget the completed generation.
  std::vector<std::uint64_t> open;
  for (const auto& [id, m] : leases_) if (!m.closed) open.push_back(id);
  close_leases(std::move(open), "completed");
  forget_generation_work(g, old_population);
  std::erase_if(verifications_, [](const Verification& v) { return v.settled || (v.side_lease == 0 && !v.spot); });
  start_generation();
  if (hooks_.work_available) hooks_.work_available();
}

// Precondition: generation_start_state_ holds the optimiser saved at the
// start of this generation.
void RunCoordinator::start_generation() {
  reset_generation_tables();
  enqueue_pending();
}

void RunCoordinator::forget_generation_work(int generation, std::size_t population) {
  std::vector<sched::ItemId> old;
  old.reserve(population);
  for (std::size_t i = 0; i < population; ++i)
    old.push_back(encode_individual({run_, generation, static_cast<int>(i), false}));
  table_.forget(old);
  leases_.clear();
  issue_order_.clear();
  duplicated_.clear();
  std::erase_if(side_leases_, [](const auto& kv) { return kv.second.kind == SideKind::duplicate; });
}

void RunCoordinator::reset_generation_tables() {
  best_before_generation_.reset();
  if (auto b = optimizer_->best()) best_before_generation_ = b->fitness;
  const std::size_t n = optimizer_->ask().size();
  fitness_.assign(n, std::nullopt);
  evaluator_.assign(n, 0);
  verified_.assign(n, 0);
  item_lease_.assign(n, 0);
  running_best_.reset();
}

void RunCoordinator::close_leases(std::vector<std::uint64_t> ids, const char* state) {
  std::vector<std::int64_t> to_close;
  for (std::uint64_t id : ids) {
    auto it = leases_.find(id);
    if (it != leases_.end()) {
      if (it->second.closed) continue;
      it->second.closed = true;
    }
    to_close.push_back(static_cast<std::int64_t>(id));
  }
  if (!to_close.empty()) {
    const std::string what = "closing " + std::to_string(to_close.size()) + " lease(s) as " + state;
    store_.close_leases(std::move(to_close), state, watch(what));
  }
}

void RunCoordinator::expire(Clock::time_point now) {
  auto reclaimed = table_.expire(now);
  if (!reclaimed.empty()) {
    log(name() + ": " + std::to_string(reclaimed.size()) + " lease(s) expired; their genomes are queued again");
    close_leases(reclaimed, "expired");
    if (hooks_.work_available) hooks_.work_available();
  }
  for (auto it = side_leases_.begin(); it != side_leases_.end();) {
    if (it->second.deadline > now) {
      ++it;
      continue;
    }
    for (std::uint64_t id : it->second.items) {
      const IndividualKey k = decode_individual(id);
      if (k.verification) {
        if (Verification* v = find_verification(k.generation, k.index); v && v->side_lease == it->first) {
          v->side_lease = 0;
          v->waiting_since = now;
        }
      } else {
        duplicated_.erase(k.index);
      }
    }
    it = side_leases_.erase(it);
    if (hooks_.work_available) hooks_.work_available();
  }
  try_advance();
}

void RunCoordinator::discard_client(std::int64_t client, store::StoreReader& reader, bool at_load) {
  if (finishing_) return;
  const int g = optimizer_->generation();
  // Its checks are moot (its results go again) and its votes do not count;
  // what another client reproduced stays.
  std::erase_if(verifications_, [&](const Verification& v) { return v.evaluator == client && !v.verified; });
  for (Verification& v : verifications_) {
    if (v.settled) continue;
    std::erase_if(v.votes, [&](const auto& p) { return p.first == client; });
  }
  // Re-evaluations it holds go to others now (its connections are closed).
  for (auto it = side_leases_.begin(); it != side_leases_.end();) {
    if (it->second.client != client) {
      ++it;
      continue;
    }
    for (std::uint64_t id : it->second.items) {
      const IndividualKey k = decode_individual(id);
      if (!k.verification) duplicated_.erase(k.index);
      else if (Verification* v = find_verification(k.generation, k.index); v && v->side_lease == it->first)
        v->side_lease = 0;
    }
    it = side_leases_.erase(it);
  }
  // Its results since its last passed check: the committed ones tell the
  // earliest generation; this generation's are known here.
  auto earliest = reader.first_unchecked_generation(run_, client);
  if (!earliest.ok()) log(name() + ": " + to_string(earliest.errors()));
  if (earliest.ok() && earliest.value() && *earliest.value() < g) {
    rewind(*earliest.value(), client, reader);
    return;
  }
  std::vector<sched::ItemId> ids;
  for (std::size_t i = 0; i < fitness_.size(); ++i)
    if (fitness_[i] && evaluator_[i] == client && !verified_[i])
      ids.push_back(encode_individual({run_, g, static_cast<int>(i), false}));
  if (at_load && ids.empty()) return;
  finish_waiting_since_ = {};
  // Always written: results of the client still in the writer's queue are
  // reset by it too (on_recorded queues them again).
  store_.rewind_run(run_, g, client, generation_start_state_, watch("the discard of client " + std::to_string(client) + "'s results"));
  if (ids.empty()) return;
  std::vector<store::StoredResult> kept;
  for (std::size_t i = 0; i < fitness_.size(); ++i)
    if (fitness_[i]) kept.push_back({static_cast<int>(i), *fitness_[i], evaluator_[i], verified_[i] != 0});
  const std::vector<std::uint8_t> state = generation_start_state_;
  std::vector<std::uint64_t> item_lease = item_lease_;  // the same generation: its leases stay
  if (auto adopted = adopt_generation(state, kept, client); !adopted.ok()) {
    log(name() + ": " + to_string(adopted.errors()));
    return;
  }
  item_lease_ = std::move(item_lease);
  log(name() + ": discarded " + std::to_string(ids.size()) + " result(s) of flagged client " + std::to_string(client) +
      " in generation " + std::to_string(g));
  table_.forget(ids);
  for (sched::ItemId id : ids) {
    const int index = decode_individual(id).index;
    table_.enqueue({id, static_cast<std::uint64_t>(run_), model_hash_, optimizer_->ask()[static_cast<std::size_t>(index)].genes, 0});
  }
  if (hooks_.work_available) hooks_.work_available();
}

void RunCoordinator::rewind(int generation, std::int64_t client, store::StoreReader& reader) {
  const int from = optimizer_->generation();
  auto state = reader.generation_state(run_, generation);
  auto results = reader.generation_results(run_, generation);
  if (!state.ok() || !results.ok() || !state.value()) {
    log(name() + ": cannot rewind to generation " + std::to_string(generation) + " for flagged client " +
        std::to_string(client) + ": " +
        (!state.ok() ? to_string(state.errors())
                     : !results.ok() ? to_string(results.errors()) : std::string("its start state is not stored")));
    return;
  }
  const std::size_t old_population = optimizer_->ask().size();
  if (auto adopted = adopt_generation(*state.value(), results.value(), client); !adopted.ok()) {
    log(name() + ": cannot rewind to generation " + std::to_string(generation) + ": " + to_string(adopted.errors()));
    return;
  }
  // One transaction: later generations go, the client's results of
  // `generation` become pending, outstanding leases expire.
  store_.rewind_run(run_, generation, client, generation_start_state_,
                    watch("the rewind to generation " + std::to_string(generation)));
  // Forget the abandoned generation's work; late results for it are
  // rejected as of unknown leases.
  for (const auto& [id, meta] : leases_) table_.reclaim_now(id);
  table_.drop_run(static_cast<std::uint64_t>(run_));
  forget_generation_work(from, old_population);
  std::erase_if(verifications_, [&](const Verification& v) { return v.generation > generation; });
  finish_waiting_since_ = {};
  enqueue_pending();
  log(name() + ": rewound from generation " + std::to_string(from) + " to generation " + std::to_string(generation) +
      " to evaluate again the results of flagged client " + std::to_string(client) + " since its last passed check");
  if (hooks_.work_available) hooks_.work_available();
}

void RunCoordinator::shutdown() {
  std::vector<std::uint64_t> open;
  for (const auto& [id, m] : leases_) if (!m.closed) open.push_back(id);
  close_leases(std::move(open), "expired");
}

std::int64_t RunCoordinator::take_result_count() { return std::exchange(results_since_stats_, 0); }

std::size_t RunCoordinator::leases_outstanding() const {
  std::size_t n = side_leases_.size();
  for (const auto& [id, m] : leases_) n += m.closed ? 0 : 1;
  return n;
}

std::size_t RunCoordinator::clients_working() const {
  std::set<std::int64_t> clients;
  for (const auto& [id, m] : leases_) if (!m.closed) clients.insert(m.client);
  for (const auto& [id, s] : side_leases_) clients.insert(s.client);
  return clients.size();
}

}  // namespace strider::server
