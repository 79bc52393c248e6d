#pragma once
// Genome text files (--genome): numbers separated by whitespace or newlines;
// '#' starts a comment that runs to the end of the line. Errors name the
// file, the line and the offending token.
#include <string>
#include <string_view>

#include "common/core/result.hpp"
#include "common/genome/genome_layout.hpp"

namespace strider::genome {

Result<Genome> parse_genome_text(std::string_view text, const std::string& source_name);
Result<Genome> load_genome_file(const std::string& path);
// The one genome-file writer: one gene per line, exact
// (common/core/exact_number.hpp), so it round-trips through parse; with a
// layout, each line has a comment naming its gene.
std::string format_genome(const GenomeLayout& layout, const Genome& genome);
std::string format_genome(const Genome& genome);

}  // namespace strider::genome
