// libFuzzer: any bytes given to load_model_text must give a model or
// diagnostics, never a crash, a throw or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/model/model_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto result = strider::load_model_text(text, "fuzz.xml");
  // Touch the outcome so every diagnostic is formatted too.
  std::size_t total = 0;
  if (result.ok()) {
    total += result->content_hash.size();
  } else {
    for (const auto& d : result.errors()) total += d.str().size();
  }
  return total == static_cast<std::size_t>(-1) ? 1 : 0;
}
