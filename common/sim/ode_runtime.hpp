#pragma once
// Process- and thread-level ODE set-up. ODE 0.16 needs dInitODE2 once and
// dAllocateODEDataForThread in every thread that steps a world; its message
// handler is process-wide, so solver messages are recorded per thread.
#include <string>

namespace strider::sim {

// Idempotent; call at the start of every thread that builds or steps a
// world (SimWorld's constructor does). Also flushes denormals to zero.
void prepare_ode_for_this_thread();

// True if ODE reported a (non-fatal) message on this thread since the last
// call; the first message's text goes to *message. Clears the flag.
bool take_solver_trouble(std::string* message);

}  // namespace strider::sim
