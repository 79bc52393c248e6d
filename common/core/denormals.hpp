#pragma once
// Flush denormals to zero on the calling thread. Denormal arithmetic can be
// 100x slower; call this at the start of every simulation thread.
namespace strider {
void flush_denormals_on_this_thread();
}
