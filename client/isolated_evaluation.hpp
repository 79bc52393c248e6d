#pragma once
// evaluate_lease_item in a child process, so that no model or genome a
// server sends can kill the client (docs/client.md "Crash isolation").
//
// Why a process: the loader's plausibility limits keep every known way of
// breaking the solver out, but ODE can still meet a state it cannot handle
// (an internal assertion, a fatal error) and then calls a handler that must
// not return, with its own state half-updated; throwing or jumping out of
// it would leave the world, its memory arena and the thread's ODE data
// inconsistent for the next evaluation. A child process may simply end:
// its handler writes the text to the parent and exits, and a signal
// (abort, segfault), a hang past the deadline or a short reply in the
// child each become an error item with a clear text.
//
// One persistent child per IsolatedEvaluator (the pool has one per
// thread): forked at the first item, from the calling thread (so it has
// that thread's ODE preparation and floating-point settings, and its
// numbers are the in-process ones bit for bit), then reused for every item
// over a socket pair with small length-prefixed frames. A request carries
// the individual, the genome and the model's hash; the model's text goes
// with it only the first time that child meets the hash (the child
// compiles and keeps it; the model an item starts a child with is
// inherited by the fork). A child that dies is reaped and replaced at the
// next item. Cost per item: two small frames (measured in docs/client.md),
// against 5-10 ms for a fork per item.
//
// A child never outlives its evaluator: it exits at end-of-file on its
// socket (the evaluator closed it, or the client died), and
// PR_SET_PDEATHSIG kills it if the thread that forked it ends. It keeps no
// descriptor of the parent's but its own socket.
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <set>
#include <string>

#include "client/model_cache.hpp"
#include "common/protocol/messages.hpp"

namespace strider::client {

struct IsolationOptions {
  // A child still running an item after this is killed (an evaluation
  // within the step limit takes minutes at most; this only catches a hang).
  std::chrono::seconds deadline{1200};
  // Test-only fault injection: the child aborts instead of evaluating.
  bool abort_in_child = false;
};

class IsolatedEvaluator {
 public:
  explicit IsolatedEvaluator(IsolationOptions options = {});
  // Closes the socket, stops and reaps the child.
  ~IsolatedEvaluator();
  IsolatedEvaluator(const IsolatedEvaluator&) = delete;
  IsolatedEvaluator& operator=(const IsolatedEvaluator&) = delete;

  // Never fails. Call from one thread, one that has prepared ODE; `model`
  // is a simulation (model.model set).
  protocol::ResultItem evaluate(const CachedModel& model, const protocol::LeaseItem& item);

  // The running child's pid, or -1 (tests).
  pid_t child() const { return pid_; }
  // Children forked so far (tests: one for many items).
  std::size_t children_started() const { return started_; }

 private:
  bool start(const CachedModel& model, std::string& error);
  // Kills (when `kill`) and reaps the child; returns its wait status.
  int stop_child(bool kill);

  IsolationOptions options_;
  int fd_ = -1;
  pid_t pid_ = -1;
  std::set<std::string> child_models_;  // hashes the running child holds
  std::size_t started_ = 0;
};

}  // namespace strider::client
