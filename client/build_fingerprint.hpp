#pragma once
// The build fingerprint sent in Hello and recorded with every result:
// results are bit-reproducible only between identical builds, so it names
// everything that can change a floating-point result.
#include <string>

namespace strider::client {

// "gcc 12.2.0; ODE 0.16.2 (ODE_double_precision ...); glibc 2.36;
// x86_64; Release -O3 -DNDEBUG -ffp-contract=off": printable ASCII, at most
// 512 bytes (the Hello limit), the same for every process of one build on
// one OS release.
std::string build_fingerprint();

}  // namespace strider::client
