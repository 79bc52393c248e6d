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

// ODE reports an internal assertion (dDebug) or a fatal error (dError)
// through a process-wide handler and then aborts; the handler must not
// return, and the solver's state is broken when it is called, so the only
// safe continuation is to end the process. The handler installed here
// formats "ODE internal error N: <message>" and passes it to `on_fatal`,
// which must end the process (e.g. report and _exit: client/
// isolated_evaluation.cpp runs each evaluation in a child process for
// this). Without one (nullptr, the default) the text goes to stderr with a
// hint and the process exits with status kFatalSolverExitStatus instead
// of aborting with a core dump. Set it before any thread simulates.
using FatalSolverHandler = void (*)(const char* text);
void set_fatal_solver_handler(FatalSolverHandler on_fatal);
inline constexpr int kFatalSolverExitStatus = 70;

// "ODE <version> (<configuration>)": the solver build, which is part of a
// client's build fingerprint (a result is bit-identical only on the same one).
std::string ode_description();

}  // namespace strider::sim
