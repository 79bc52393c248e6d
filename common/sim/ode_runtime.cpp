#include "common/sim/ode_runtime.hpp"

#include <ode/ode.h>

#include <cstdarg>
#include <cstdio>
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
  });
  if (!t_data.allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    t_data.allocated = true;
  }
  flush_denormals_on_this_thread();
}

bool take_solver_trouble(std::string* message) {
  if (!t_trouble) return false;
  if (message) *message = t_message;
  t_trouble = false;
  t_message[0] = 0;
  return true;
}

}  // namespace strider::sim
