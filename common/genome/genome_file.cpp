#include "common/genome/genome_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/core/exact_number.hpp"

namespace strider::genome {

Result<Genome> parse_genome_text(std::string_view text, const std::string& source_name) {
  Genome genes;
  Diagnostics errors;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') { ++line; ++i; continue; }
    if (c == ' ' || c == '\t' || c == '\r' || c == ',' ) { ++i; continue; }
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r' &&
           text[j] != '\n' && text[j] != '#' && text[j] != ',')
      ++j;
    const std::string token(text.substr(i, j - i));
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &end);
    Diagnostic d;
    d.file = source_name;
    d.line = line;
    if (end != token.c_str() + token.size() || token.empty()) {
      d.message = "'" + token.substr(0, 40) + "' (value " + std::to_string(genes.size()) +
                  ") is not a number";
      errors.push_back(d);
    } else if (!std::isfinite(v)) {
      d.message = "'" + token.substr(0, 40) + "' (value " + std::to_string(genes.size()) +
                  ") is not a finite number";
      errors.push_back(d);
    }
    genes.push_back(v);
    i = j;
  }
  if (errors.empty() && genes.empty()) {
    Diagnostic d;
    d.file = source_name;
    d.message = "no genes found";
    errors.push_back(d);
  }
  if (!errors.empty()) return errors;
  return genes;
}

Result<Genome> load_genome_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostic d;
    d.file = path;
    d.message = "cannot open genome file";
    return Result<Genome>::failure(d);
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    Diagnostic d;
    d.file = path;
    d.message = "cannot read genome file";
    return Result<Genome>::failure(d);
  }
  return parse_genome_text(ss.str(), path);
}

namespace {
std::string format_lines(const Genome& genome, const GenomeLayout* layout) {
  std::string out;
  for (std::size_t i = 0; i < genome.size(); ++i) {
    out += exact_number(genome[i]);
    if (layout && i < layout->gene_count()) out += "  # " + std::to_string(i) + " " + layout->describe(i);
    out += '\n';
  }
  return out;
}
}  // namespace

std::string format_genome(const GenomeLayout& layout, const Genome& genome) { return format_lines(genome, &layout); }

std::string format_genome(const Genome& genome) { return format_lines(genome, nullptr); }

}  // namespace strider::genome
