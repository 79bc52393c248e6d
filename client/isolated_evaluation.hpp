#pragma once
// evaluate_lease_item in a child process, so that no model or genome a
// server sends can kill the client (docs/client.md "Crash isolation").
//
// Why a process: the loader's plausibility limits keep every known way of
// breaking the solver out, but ODE can still meet a state it cannot handle
// (an internal assertion, a fatal error) and then calls a handler that must
// not return, with its own state half-updated; throwing or jumping out of
// it would leave the world, its memory arena and the thread's ODE data
// inconsistent for the next evaluation. A forked child may simply end: its
// handler writes the text to the parent and exits, and a signal (abort,
// segfault), a hang past the deadline or a short reply in the child each
// become an error item with a clear text. The child runs the same code on
// the same bytes with the same floating-point settings (fork keeps the
// thread's denormal mode), so its numbers are bit-identical to an
// in-process evaluation. Cost: one fork, exit and wait per item, measured
// at 5-10 ms on a fully loaded 2-core machine (isolated_evaluation_test
// prints the ratio): a few per cent of a search evaluation of ~10^4 steps.
// A fresh process per item also means nothing of one evaluation (a broken
// ODE state, a leak) can reach the next.
#include <chrono>

#include "client/model_cache.hpp"
#include "common/protocol/messages.hpp"

namespace strider::client {

struct IsolationOptions {
  // A child still running after this is killed (an evaluation within the
  // step limit takes minutes at most; this only catches a hang).
  std::chrono::seconds deadline{1200};
  // Test-only fault injection: the child aborts instead of evaluating.
  bool abort_in_child = false;
};

// Never fails; call from a thread that has prepared ODE (the child
// inherits it).
protocol::ResultItem evaluate_isolated(const CachedModel& model, const protocol::LeaseItem& item,
                                       const IsolationOptions& options = {});

}  // namespace strider::client
