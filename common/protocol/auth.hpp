#pragma once
// Challenge-response authentication with a shared token. The token never
// crosses the wire: the server sends a fresh nonce, the client answers with
// its own nonce and HMAC-SHA256(token, server_nonce || client_nonce ||
// client_id), and the server recomputes and compares in constant time.
// The client's nonce means the MAC also covers randomness the client chose,
// so a malicious server cannot make it sign a message of the server's
// choosing alone.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "common/core/result.hpp"

namespace strider::protocol {

inline constexpr std::size_t kNonceBytes = 32;
inline constexpr std::size_t kMacBytes = 32;
using Nonce = std::array<std::uint8_t, kNonceBytes>;
using Mac = std::array<std::uint8_t, kMacBytes>;

// A fresh nonce from OpenSSL's CSPRNG (RAND_bytes). This is the one place in
// Strider where randomness is not seeded, by design: a nonce that could be
// replayed from a seed would let a recorded handshake be replayed. Fails
// only when the CSPRNG cannot be seeded by the operating system.
Result<Nonce> make_nonce();

// HMAC-SHA256 of `data` under `key` (OpenSSL).
Mac hmac_sha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> data);

// The AuthResponse MAC: HMAC-SHA256(token, server_nonce || client_nonce ||
// client_id). The nonces have fixed length, so the concatenation is
// unambiguous.
Mac compute_auth_mac(std::string_view token, const Nonce& server_nonce, const Nonce& client_nonce,
                     std::string_view client_id);

// True when `received` is the MAC for this token and handshake, compared in
// constant time (CRYPTO_memcmp). An empty token never verifies.
bool verify_auth_mac(std::string_view token, const Nonce& server_nonce, const Nonce& client_nonce,
                     std::string_view client_id, const Mac& received);

}  // namespace strider::protocol
