#pragma once
// What every optimiser shares: the total order that picks the best, the
// bound checks, and the parts of saved state laid out the same way in each
// (header, random state, population, best individual). The readers stay
// with each optimiser, whose validation differs.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/diagnostic.hpp"
#include "common/core/result.hpp"
#include "common/core/exact_number.hpp"
#include "common/core/rng.hpp"
#include "common/objective/gene_bound.hpp"
#include "common/core/byte_codec.hpp"
#include "server/opt/optimizer.hpp"

namespace strider::opt {

inline constexpr std::string_view kStateMagic = "STROPT1";  // + NUL; then the type tag

// (fitness desc, generation asc, index asc): a total order, so "best" never
// depends on arrival order.
bool better(double fitness, int generation, int index, const BestIndividual& best);

// Every bad bound (finite, lo < hi; at least one gene, at most max_genes),
// as diagnostics from `source` ("ga", "cmaes").
Diagnostics check_bounds(const std::vector<GeneBound>& bounds, std::string_view source,
                         std::size_t max_genes = std::numeric_limits<std::size_t>::max());

// Right length and every gene within its bounds (NaN is not).
bool inside(const std::vector<double>& genes, const std::vector<GeneBound>& bounds);

// The current generation as every optimiser keeps it: its candidates, how
// many are told, and over the run the best individual and the evaluations.
struct GenerationTally {
  int told = 0;
  std::optional<BestIndividual> best;
  std::int64_t evaluations = 0;
};

// The tell rules every optimiser shares (optimizer.hpp): a known index and a
// finite fitness; the same value twice is a harmless duplicate, a different
// one an error. Records the fitness in population[index] and the tally.
// Diagnostics come from `source` ("ga", "cmaes").
Result<TellOutcome> tell_candidate(std::string_view source, int generation, int index, double fitness,
                                   std::vector<Candidate>& population, GenerationTally& tally);
// Indices still waiting for a fitness, ascending.
std::vector<int> pending_indices(const std::vector<Candidate>& population);
// Best and mean of a complete generation, summed in index order (the same
// bits whatever the tell order).
GenerationSummary summarise(int generation, const std::vector<Candidate>& population);

// Magic, NUL, tag, version, params text, seed, gene count, bounds.
void write_state_header(ByteWriter& w, std::string_view kind, std::uint32_t version, const std::string& params_text,
                        std::uint64_t seed, const std::vector<GeneBound>& bounds);
// 4 state words, has-spare flag, spare normal deviate.
void write_rng(ByteWriter& w, const Rng& rng);
// u32 count, then per individual its genes, told flag and fitness.
void write_population(ByteWriter& w, const std::vector<Candidate>& population);
// has-best flag, then generation, index, fitness and genes.
void write_best(ByteWriter& w, const std::optional<BestIndividual>& best);

// Readers of those parts, for restore(). Each returns "" or why the bytes
// are not a valid state (the caller names the byte offset).
// The header up to the gene count: magic, type tag `kind`, `version`
// (`label` names the optimiser in messages: "GA"), params text, seed.
std::string read_state_start(ByteCursor& r, std::string_view kind, std::string_view label, std::uint32_t version,
                             std::string& params_text, std::uint64_t& seed, std::uint32_t& genes);
std::string read_bounds(ByteCursor& r, std::uint32_t genes, std::vector<GeneBound>& bounds);
std::string read_rng(ByteCursor& r, Rng& rng);
// `count` individuals inside `bounds`; tally.told counts those with a fitness.
std::string read_population(ByteCursor& r, std::uint32_t count, const std::vector<GeneBound>& bounds,
                            std::vector<Candidate>& population, GenerationTally& tally);
// The best individual, from a generation up to `generation` and an index
// below `index_limit`.
std::string read_best(ByteCursor& r, std::uint32_t generation, std::uint32_t index_limit,
                      const std::vector<GeneBound>& bounds, GenerationTally& tally);

}  // namespace strider::opt
