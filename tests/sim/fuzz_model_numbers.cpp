// libFuzzer with a number mutator: the inputs are model texts, and each
// mutation replaces one number with an extreme variant (number_mutation.hpp)
// so the file stays valid XML and the physics is what is fuzzed; one in
// four mutations is libFuzzer's own byte mutation. Every mutant must load
// with diagnostics or simulate a short plausible run (mutant_probe.hpp);
// anything else aborts, which libFuzzer reports with the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/sim/ode_runtime.hpp"
#include "tests/sim/mutant_probe.hpp"
#include "tests/sim/number_mutation.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto numbers = strider::test::find_numbers(text);
  if (numbers.empty() || seed % 4 == 0) return LLVMFuzzerMutate(data, size, max_size);
  const auto& span = numbers[(seed / 4) % numbers.size()];
  const std::string mutant = strider::test::mutate_number(text, span, seed / 7);
  if (mutant.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, mutant.data(), mutant.size());
  return mutant.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto problem = strider::test::probe_model_text(text)) {
    std::fprintf(stderr, "fuzz_model_numbers: %s\n", problem->c_str());
    std::abort();
  }
  return 0;
}
