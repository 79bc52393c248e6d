// Every number of the test biped and of a morphed Homo round (explicit
// start state) replaced by each extreme variant in turn (number_mutation.hpp):
// each mutant loads with a diagnostic or simulates a short run with a
// plausible outcome; none hangs, crashes or aborts inside ODE.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/sim/mutant_probe.hpp"
#include "tests/sim/number_mutation.hpp"

namespace strider {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void sweep(const std::string& path, std::size_t stride) {
  const std::string text = read(path);
  ASSERT_TRUE(load_model_text(text, path).ok());
  const auto numbers = test::find_numbers(text);
  ASSERT_GT(numbers.size(), 100u);
  std::size_t loaded = 0, tried = 0;
  // Every kind for every `stride`-th number, offset so all kinds meet all numbers across strides.
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    for (std::size_t kind = 0; kind < test::kNumberMutations; ++kind) {
      if ((i + kind) % stride != 0) continue;
      ++tried;
      const std::string mutant = test::mutate_number(text, numbers[i], kind);
      if (load_model_text(mutant, "m.xml").ok()) ++loaded;
      const auto problem = test::probe_model_text(mutant);
      EXPECT_FALSE(problem) << path << ": number " << i << " (" << text.substr(numbers[i].begin, numbers[i].end - numbers[i].begin)
                            << " at offset " << numbers[i].begin << "), mutation " << kind << ": " << *problem;
    }
  }
  // Both outcomes occur: the sweep tests the limits, not only the parser.
  EXPECT_GT(loaded, tried / 10) << "of " << tried;
  EXPECT_LT(loaded, tried) << "of " << tried;
}

TEST(NumberMutation, TestBiped) { sweep(STRIDER_MODELS_DIR "/test-biped.xml", 1); }

TEST(NumberMutation, MorphedHomoRound) { sweep(STRIDER_SOURCE_DIR "/results/experiments/homo-before-knee-stop/rounds/round-06.xml", 3); }

}  // namespace
}  // namespace strider
