#include "server/coordinator/coordinator.hpp"

#include <unistd.h>

#include <algorithm>
#include <boost/asio/post.hpp>

#include "server/campaign/campaign_plan.hpp"
#include "server/coordinator/wire_ids.hpp"

namespace strider::server {

Coordinator::Coordinator(boost::asio::io_context& io, store::Store& store, CoordinatorOptions options, LogSink log)
    : io_(io), store_(store), options_(options), log_(std::move(log)), timer_(io) {}

std::shared_ptr<Coordinator> Coordinator::create(boost::asio::io_context& io, store::Store& store,
                                                 CoordinatorOptions options, LogSink log) {
  return std::shared_ptr<Coordinator>(new Coordinator(io, store, options, std::move(log)));
}

void Coordinator::post(std::function<void()> fn) {
  std::weak_ptr<Coordinator> weak = weak_from_this();
  boost::asio::post(io_, [weak, fn = std::move(fn)] {
    if (auto self = weak.lock(); self && self->running_) fn();
  });
}

RunHooks Coordinator::hooks() {
  std::weak_ptr<Coordinator> weak = weak_from_this();
  RunHooks h;
  h.log = log_;
  h.post = [weak](std::function<void()> fn) {
    if (auto self = weak.lock()) self->post(std::move(fn));
  };
  // The other hooks run on the io thread while the coordinator is alive.
  h.is_flagged = [this](std::int64_t c) { return flagged_.count(c) != 0; };
  h.is_connected = [this](std::int64_t c) { return connected_.count(c) != 0; };
  h.verifier_available = [this](const std::set<std::int64_t>& excluded) {
    for (const auto& [c, n] : connected_)
      if (!excluded.count(c) && !flagged_.count(c)) return true;
    return false;
  };
  h.work_available = [this] { wake_parked(); };
  h.finished = [weak](std::int64_t run) {
    auto self = weak.lock();
    if (!self) return;
    self->runs_.erase(run);
    self->dropped_.insert(run);
    self->poll_campaigns();  // a campaign's next round starts without waiting for the poll
  };
  h.flag = [this](std::int64_t client, const std::string& reason) { flag(client, reason); };
  h.trust = &trust_;
  h.now = options_.now;
  return h;
}

Result<std::size_t> Coordinator::start() {
  auto reader = store_.reader();
  if (!reader.ok()) return reader.errors();
  reader_ = std::move(reader).value();
  auto flagged = reader_->flagged_clients();
  if (!flagged.ok()) return flagged.errors();
  for (const auto& f : flagged.value()) flagged_[f.id] = f.reason;
  started_ms_ = std::chrono::duration_cast<std::chrono::milliseconds>(
                    std::chrono::system_clock::now().time_since_epoch()).count();
  running_ = true;
  poll_runs();
  last_poll_ = last_stats_ = now();
  schedule_tick();
  return runs_.size();
}

void Coordinator::stop() {
  if (!running_) return;
  running_ = false;
  timer_.cancel();
  // Leases stay outstanding in the store: the next server re-creates them
  // and still accepts their late results.
  runs_.clear();
  parked_.clear();
}

void Coordinator::drain() {
  draining_ = true;
  for (Parked& p : parked_)
    if (auto link = p.link.lock(); link && link->is_open()) link->send(protocol::NoWork{options_.retry_after_ms});
  parked_.clear();
}

void Coordinator::schedule_tick() {
  timer_.expires_after(options_.tick);
  std::weak_ptr<Coordinator> weak = weak_from_this();
  timer_.async_wait([weak](const boost::system::error_code& ec) {
    auto self = weak.lock();
    if (ec || !self || !self->running_) return;
    self->tick();
    self->schedule_tick();
  });
}

void Coordinator::tick() {
  const auto now = this->now();
  // Runs may finish (and leave runs_) inside expire: iterate over ids.
  std::vector<std::int64_t> ids;
  for (const auto& [id, run] : runs_) ids.push_back(id);
  for (std::int64_t id : ids)
    if (auto it = runs_.find(id); it != runs_.end()) it->second->expire(now);
  while (!parked_.empty() && now - parked_.front().since >= options_.park_limit) {
    if (auto link = parked_.front().link.lock(); link && link->is_open())
      link->send(protocol::NoWork{options_.retry_after_ms});
    parked_.pop_front();
  }
  if (now - last_poll_ >= options_.poll) {
    last_poll_ = now;
    poll_runs();
  }
  if (now - last_stats_ >= options_.stats) {
    write_stats(now);
    last_stats_ = now;
  }
  serve_parked();
}

void Coordinator::poll_campaigns() {
  auto campaigns = reader_->campaigns();
  if (!campaigns.ok()) {
    log("campaign poll failed: " + to_string(campaigns.errors()));
    return;
  }
  for (const store::CampaignInfo& c : campaigns.value()) {
    if (c.state != store::CampaignState::running || campaigns_advancing_.count(c.id)) continue;
    auto rounds = reader_->campaign_rounds(c.id);
    if (!rounds.ok() || rounds.value().empty()) continue;
    // Ready: the open round's run is done, or the round was imported (no run).
    const store::CampaignRound& open = rounds.value().back();
    if (open.run != 0) {
      const auto run = reader_->run_info(open.run);
      if (!run.ok() || run.value().state != store::RunState::done) continue;
    }
    // The open round's run is done: plan what follows (a morph simulation
    // at most, a fraction of a second) and write it in one transaction.
    // The lookups note a failed read: it may be transient, unlike a
    // plan that fails on what it read (PlanRetry).
    bool read_failed = false;
    campaign::PlanInputs inputs;
    inputs.best_genome = [this, &read_failed](std::int64_t r) {
      auto best = reader_->best_genome(r);
      if (!best.ok()) read_failed = true;
      return best;
    };
    inputs.model_text = [this, &read_failed](const std::string& hash) -> Result<std::string> {
      auto xml = reader_->model_xml(hash);
      if (!xml.ok()) {
        read_failed = true;
        return xml.errors();
      }
      if (!xml.value()) return Result<std::string>::failure(Diagnostic{"database", 0, "model " + hash, "", "not found"});
      return *xml.value();
    };
    auto plan = campaign::plan_next(c, rounds.value(), inputs);
    std::weak_ptr<Coordinator> weak = weak_from_this();
    const std::int64_t id = c.id;
    const std::string planning = "round " + std::to_string(open.round + 1) + " cannot be planned: ";
    if (!plan.ok() && plan_retry_.retry(id, read_failed)) {
      log("campaign " + std::to_string(id) + " " + planning + "reading the database failed (" +
          std::to_string(plan_retry_.failures(id)) + " of " + std::to_string(plan_retry_.attempts()) +
          " reads in a row), tried again at the next poll: " + to_string(plan.errors()));
      continue;
    }
    if (!plan.ok()) {
      // Paused, saying why, rather than left "running" with nothing to run:
      // `strider campaign status` shows it, and `campaign resume` tries the
      // plan again once the cause is put right. The open round stays open,
      // so nothing it found is lost.
      const std::string why = "paused: " + planning + to_string(plan.errors()) +
                              (read_failed ? " (after " + std::to_string(plan_retry_.attempts()) +
                                                 " failed reads of the database in a row)"
                                           : "");
      log("campaign " + std::to_string(id) + " " + why);
      campaigns_advancing_.insert(id);
      store_.set_campaign_state(id, store::CampaignState::paused, why, [weak, id](const store::WriteResult& r) {
        if (auto self = weak.lock())
          self->post([self, id, ok = r.ok(), err = r.ok() ? std::string() : to_string(r.errors())] {
            self->campaigns_advancing_.erase(id);
            if (!ok) self->log("campaign " + std::to_string(id) + " could not be paused: " + err);
          });
      });
      continue;
    }
    plan_retry_.reset(id);
    const store::CampaignAdvance& a = plan.value().advance;
    log("campaign " + std::to_string(c.id) + " round " + std::to_string(a.round) + " done (" +
        (a.good_quality ? "good quality" : "not good quality") + "): " +
        (a.next ? "round " + std::to_string(a.round + 1) + " starts (" + a.next->run.name + ")" : "ends: " + a.outcome));
    campaigns_advancing_.insert(c.id);
    store_.advance_campaign(a, plan.value().optimizer.get(), [weak, id](const store::WriteResult& r) {
      if (auto self = weak.lock())
        self->post([self, id, ok = r.ok(), why = r.ok() ? std::string() : to_string(r.errors())] {
          self->campaigns_advancing_.erase(id);
          if (!ok) self->log("campaign " + std::to_string(id) + " advance failed: " + why);
          self->poll_runs();  // load the new round's run now
        });
    });
  }
}

void Coordinator::poll_runs() {
  poll_campaigns();
  std::set<std::int64_t> active;
  for (store::RunState state : {store::RunState::running, store::RunState::pending}) {
    auto ids = reader_->runs_in_state(state);
    if (!ids.ok()) {
      log("database poll failed: " + to_string(ids.errors()));
      return;
    }
    active.insert(ids.value().begin(), ids.value().end());
  }
  for (auto it = runs_.begin(); it != runs_.end();) {
    if (active.count(it->first) || it->second->finishing()) {
      ++it;
      continue;
    }
    log("run " + std::to_string(it->first) + " is no longer running (paused or cancelled): its leases are dropped");
    it->second->shutdown();
    dropped_.insert(it->first);
    it = runs_.erase(it);
  }
  for (std::int64_t id : active)
    if (!runs_.count(id)) load_run(id);
}

void Coordinator::load_run(std::int64_t id) {
  auto run = RunCoordinator::load(store_, *reader_, id, options_.run, hooks(), now());
  if (!run.ok()) {
    // Logged once: the run is left alone until it changes state.
    if (dropped_.insert(id).second) log("run " + std::to_string(id) + " cannot be served: " + to_string(run.errors()));
    return;
  }
  std::unique_ptr<RunCoordinator> rc = std::move(run).value();
  models_[rc->model_hash()] = rc->model_text();
  log("run " + std::to_string(id) + " active at generation " + std::to_string(rc->generation()) + " (" +
      std::to_string(rc->optimizer().pending().size()) + " genomes to evaluate)");
  dropped_.erase(id);
  RunCoordinator& ref = *rc;
  // A client flagged while this run was not loaded (or a rewind lost in a
  // crash after the flag was committed): its unchecked results go again.
  for (const auto& [client, reason] : flagged_) ref.discard_client(client, *reader_, true);
  runs_[id] = std::move(rc);
  ref.expire(now());  // a generation complete before the restart advances now
  wake_parked();
}

void Coordinator::write_stats(Clock::time_point now) {
  const double elapsed_s = std::max(1e-3, std::chrono::duration<double>(now - last_stats_).count());
  store::ServerHeartbeat hb;
  hb.pid = static_cast<std::int64_t>(::getpid());
  hb.listen = listen_;
  hb.started_ms = started_ms_;
  hb.clients_connected = static_cast<std::int64_t>(links_.size());
  for (auto& [id, run] : runs_) {
    store::RunLiveStats r;
    r.run = id;
    r.evaluations_per_s = static_cast<double>(run->take_result_count()) / elapsed_s;
    r.clients_working = static_cast<std::int64_t>(run->clients_working());
    r.leases_outstanding = static_cast<std::int64_t>(run->leases_outstanding());
    hb.runs.push_back(r);
  }
  if (options_.live_board) publish_live(hb, elapsed_s);
  store_.update_live_stats(std::move(hb));
}

void Coordinator::publish_live(const store::ServerHeartbeat& hb, double elapsed_s) {
  LiveSnapshot s;
  s.updated_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                     std::chrono::system_clock::now().time_since_epoch()).count();
  s.started_ms = started_ms_;
  s.listen = listen_;
  s.runs = hb.runs;
  std::map<std::int64_t, LiveClient> by_id;
  for (const auto& [raw, weak] : links_) {
    auto link = weak.lock();
    if (!link) continue;
    LiveClient& c = by_id[link->client_id()];
    if (c.connections++ == 0) {
      c.id = link->client_id();
      c.name = link->client_name();
      c.peer = link->peer();
    }
  }
  for (auto& [id, c] : by_id) {
    c.results = client_results_[id];
    c.evaluations_per_s = static_cast<double>(c.results - client_results_at_tick_[id]) / elapsed_s;
    s.clients.push_back(std::move(c));
  }
  client_results_at_tick_ = client_results_;
  options_.live_board->publish(std::move(s));
}

std::optional<std::string> Coordinator::flag_reason(std::int64_t client) const {
  auto it = flagged_.find(client);
  if (it == flagged_.end()) return std::nullopt;
  return it->second;
}

void Coordinator::attach(const LinkPtr& link) {
  links_[link.get()] = link;
  ++connected_[link->client_id()];
}

void Coordinator::detach(const ClientLink& link) {
  if (links_.erase(&link) == 0) return;
  auto it = connected_.find(link.client_id());
  if (it != connected_.end() && --it->second <= 0) connected_.erase(it);
  // A disconnected holder's genomes may now be duplicated to idle clients.
  wake_parked();
}

void Coordinator::flag(std::int64_t client, const std::string& reason) {
  if (flagged_.count(client)) return;
  flagged_[client] = reason;
  log("client " + std::to_string(client) + " flagged: " + reason);
  std::weak_ptr<Coordinator> weak = weak_from_this();
  store_.flag_client(client, reason, [weak, client](const store::WriteResult& w) {
    if (w.ok()) return;
    if (auto self = weak.lock())
      self->post([self, client, why = to_string(w.errors())] {
        // Still refused and discarded by this server; a restarted one would
        // accept it again.
        self->log("client " + std::to_string(client) + ": the flag could not be stored: " + why);
      });
  });
  std::vector<LinkPtr> victims;
  for (const auto& [ptr, weak] : links_)
    if (auto l = weak.lock(); l && l->client_id() == client) victims.push_back(l);
  for (const LinkPtr& l : victims) l->fail(protocol::ErrorCode::kUnauthenticated, "client '" + l->client_name() + "' is flagged: " + reason);
  for (auto& [id, run] : runs_) run->discard_client(client, *reader_);
  wake_parked();
}

std::optional<int> Coordinator::run_generation(std::int64_t run) const {
  auto it = runs_.find(run);
  if (it == runs_.end()) return std::nullopt;
  return it->second->generation();
}

bool Coordinator::try_issue(const LinkPtr& link, std::size_t max_items, Clock::time_point now) {
  const std::int64_t client = link->client_id();
  if (flagged_.count(client) || runs_.empty()) return false;
  // Verifications first: they gate the generation advance.
  for (auto& [id, run] : runs_) {
    if (auto lease = run->issue_verification(client, max_items, now)) {
      link->send(*lease);
      return true;
    }
  }
  // Regular work, round robin over the runs.
  auto start = runs_.upper_bound(round_robin_);
  for (std::size_t k = 0; k < runs_.size(); ++k) {
    if (start == runs_.end()) start = runs_.begin();
    if (auto lease = start->second->issue(client, max_items, now)) {
      round_robin_ = start->first;
      link->send(*lease);
      return true;
    }
    ++start;
  }
  for (auto& [id, run] : runs_) {
    if (auto lease = run->issue_duplicates(client, max_items, now)) {
      link->send(*lease);
      return true;
    }
  }
  return false;
}

void Coordinator::wake_parked() {
  if (serve_posted_ || parked_.empty()) return;
  serve_posted_ = true;
  post([this] { serve_parked(); });
}

void Coordinator::serve_parked() {
  serve_posted_ = false;
  if (parked_.empty()) return;
  const auto now = this->now();
  std::deque<Parked> waiting;
  while (!parked_.empty()) {
    Parked p = std::move(parked_.front());
    parked_.pop_front();
    auto link = p.link.lock();
    if (!link || !link->is_open()) continue;
    if (!try_issue(link, p.max_items, now)) waiting.push_back(std::move(p));
  }
  parked_ = std::move(waiting);
}

void Coordinator::on_work_request(const LinkPtr& link, const protocol::WorkRequest& request) {
  if (!running_ || draining_) {
    link->send(protocol::NoWork{options_.retry_after_ms});
    return;
  }
  const std::size_t max_items =
      std::clamp<std::size_t>(request.max_genomes, 1, std::max<std::size_t>(1, options_.run.max_lease_items));
  const auto now = this->now();
  if (!try_issue(link, max_items, now)) parked_.push_back({link, max_items, now});
}

void Coordinator::on_heartbeat(const LinkPtr& link, const protocol::Heartbeat& heartbeat) {
  const auto now = this->now();
  for (std::uint64_t lease : heartbeat.lease_ids)
    if (auto it = runs_.find(lease_run(lease)); it != runs_.end()) it->second->heartbeat(lease, link->client_id(), now);
}

void Coordinator::on_model_request(const LinkPtr& link, const protocol::ModelRequest& request) {
  auto it = models_.find(request.model_hash);
  if (it == models_.end()) {
    const std::string text = "unknown model " + request.model_hash;
    log(link->peer() + ": ModelRequest: " + text);
    link->fail(protocol::ErrorCode::kUnknownModel, text);
    return;
  }
  link->send(protocol::ModelData{it->first, it->second});
}

void Coordinator::on_result_batch(const LinkPtr& link, const protocol::ResultBatch& batch) {
  const std::int64_t client = link->client_id();
  if (flagged_.count(client)) return;  // its connection is being closed
  const std::int64_t run_id = lease_run(batch.lease_id);
  auto it = runs_.find(run_id);
  BatchOutcome outcome;
  if (it == runs_.end()) {
    outcome.reject = dropped_.count(run_id) ? "run " + std::to_string(run_id) +
                                                  " is not running (paused, cancelled or done); results for lease " +
                                                  std::to_string(batch.lease_id) + " are not recorded"
                                            : "unknown lease " + std::to_string(batch.lease_id);
  } else {
    outcome = it->second->accept(client, batch, now());
  }
  if (!outcome.reject) client_results_[client] += static_cast<std::int64_t>(outcome.record.size());
  if (outcome.reject) {
    log(link->peer() + ": ResultBatch for lease " + std::to_string(batch.lease_id) + " rejected: " + *outcome.reject);
    link->send(protocol::ResultReject{batch.lease_id, *outcome.reject});
    return;
  }
  // Acknowledge only once the results (or, for resends, everything written
  // before them) are committed.
  auto records = std::make_shared<std::vector<store::EvaluationResult>>(std::move(outcome.record));
  auto acks = std::make_shared<std::vector<std::uint64_t>>(std::move(outcome.ack_ids));
  std::weak_ptr<ClientLink> weak_link = link;
  std::weak_ptr<Coordinator> weak = weak_from_this();
  const std::uint64_t lease = batch.lease_id;
  auto done = [weak, weak_link, run_id, lease, records, acks](const store::WriteResult& w) {
    auto self = weak.lock();
    if (!self) return;
    self->post([self_weak = weak, weak_link, run_id, lease, records, acks, ok = w.ok(),
                error = w.ok() ? std::string() : to_string(w.errors())] {
      auto self = self_weak.lock();
      auto run = self->runs_.find(run_id);
      if (!ok) {
        self->log("run " + std::to_string(run_id) + ": results of lease " + std::to_string(lease) +
                  " could not be stored (not acknowledged): " + error);
        if (run != self->runs_.end()) run->second->on_record_failed(*records);
        return;
      }
      if (run != self->runs_.end() && !records->empty()) run->second->on_recorded(*records);
      if (auto l = weak_link.lock(); l && l->is_open() && !acks->empty())
        l->send(protocol::ResultAck{lease, *acks});
    });
  };
  if (records->empty()) {
    store_.writer().submit([](store::SqliteDb&) -> store::WriteResult { return std::int64_t{0}; }, std::move(done));
  } else {
    store_.record_results(*records, std::move(done));
  }
}

}  // namespace strider::server
