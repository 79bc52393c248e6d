#include "common/protocol/auth.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>

#include <cassert>
#include <vector>

namespace strider::protocol {

Result<Nonce> make_nonce() {
  Nonce n{};
  if (RAND_bytes(n.data(), static_cast<int>(n.size())) != 1) {
    Diagnostic d;
    d.element = "nonce";
    d.message = "the system random number generator failed (RAND_bytes)";
    return Result<Nonce>::failure(std::move(d));
  }
  return n;
}

Mac hmac_sha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> data) {
  Mac mac{};
  unsigned int len = 0;
  // A zero-length key still needs a valid pointer for OpenSSL.
  static const std::uint8_t kEmpty = 0;
  const std::uint8_t* k = key.empty() ? &kEmpty : key.data();
  const std::uint8_t* d = data.empty() ? &kEmpty : data.data();
  const unsigned char* out = HMAC(EVP_sha256(), k, static_cast<int>(key.size()), d, data.size(),
                                  mac.data(), &len);
  // Only fails on allocation failure inside OpenSSL: a programming-level fault.
  assert(out != nullptr && len == kMacBytes);
  (void)out;
  return mac;
}

Mac compute_auth_mac(std::string_view token, const Nonce& server_nonce, const Nonce& client_nonce,
                     std::string_view client_id) {
  std::vector<std::uint8_t> data;
  data.reserve(2 * kNonceBytes + client_id.size());
  data.insert(data.end(), server_nonce.begin(), server_nonce.end());
  data.insert(data.end(), client_nonce.begin(), client_nonce.end());
  data.insert(data.end(), client_id.begin(), client_id.end());
  const auto* key = reinterpret_cast<const std::uint8_t*>(token.data());
  return hmac_sha256(std::span<const std::uint8_t>(key, token.size()), data);
}

bool verify_auth_mac(std::string_view token, const Nonce& server_nonce, const Nonce& client_nonce,
                     std::string_view client_id, const Mac& received) {
  if (token.empty()) return false;
  const Mac expected = compute_auth_mac(token, server_nonce, client_nonce, client_id);
  return CRYPTO_memcmp(expected.data(), received.data(), kMacBytes) == 0;
}

}  // namespace strider::protocol
