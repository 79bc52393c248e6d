#include "common/core/denormals.hpp"

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

namespace strider {
void flush_denormals_on_this_thread() {
#if defined(__SSE__) || defined(__x86_64__)
  // FTZ (bit 15) and DAZ (bit 6) in MXCSR.
  _mm_setcsr(_mm_getcsr() | 0x8040);
#endif
}
}  // namespace strider
