#include "common/sim/ode_runtime.hpp"

#include <ode/ode.h>

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "common/core/denormals.hpp"

namespace strider::sim {
namespace {

thread_local bool t_trouble = false;
thread_local char t_message[256] = {0};

void on_ode_message(int errnum, const char* msg, va_list ap) {
  if (t_trouble) return;  // keep the first message of a run
  t_trouble = true;
  char text[200];
  std::vsnprintf(text, sizeof text, msg, ap);
  std::snprintf(t_message, sizeof t_message, "ODE message %d: %s", errnum, text);
}

std::atomic<FatalSolverHandler> g_on_fatal{nullptr};

// ODE calls this and aborts if it returns: format, hand over, end.
void on_ode_fatal(int errnum, const char* msg, va_list ap) {
  char detail[400];
  std::vsnprintf(detail, sizeof detail, msg, ap);
  char text[512];
  std::snprintf(text, sizeof text, "ODE internal error %d: %s", errnum, detail);
  if (const FatalSolverHandler handler = g_on_fatal.load()) handler(text);
  std::fprintf(stderr,
               "strider: the simulator stopped: %s (the model or genome drove the solver into a state it cannot "
               "handle; docs/model-format.md \"Plausibility limits\")\n",
               text);
  std::fflush(stderr);
  std::_Exit(kFatalSolverExitStatus);
}

// Releases this thread's ODE data when the thread ends.
struct ThreadData {
  bool allocated = false;
  ~ThreadData() {
    if (allocated) dCleanupODEAllDataForThread();
  }
};
thread_local ThreadData t_data;

}  // namespace

void prepare_ode_for_this_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&on_ode_message);
    dSetDebugHandler(&on_ode_fatal);
    dSetErrorHandler(&on_ode_fatal);
  });
  if (!t_data.allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    t_data.allocated = true;
  }
  flush_denormals_on_this_thread();
}

void set_fatal_solver_handler(FatalSolverHandler on_fatal) { g_on_fatal.store(on_fatal); }

bool take_solver_trouble(std::string* message) {
  if (!t_trouble) return false;
  if (message) *message = t_message;
  t_trouble = false;
  t_message[0] = 0;
  return true;
}

std::string ode_description() {
  return std::string("ODE " STRIDER_ODE_VERSION " (") + dGetConfiguration() + ")";
}

}  // namespace strider::sim
