// Corpora of "utterance<TAB>logical form" lines, and reviewable label corrections.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/source.hpp"

namespace nlbtc {

struct Example {
  int line = 0;              // 1-based line in the corpus file
  std::string utterance;     // whitespace-normalized
  std::string logical_form;  // whitespace-normalized
  int lf_column = 1;         // column where the LF starts in the file line
  bool tab_recovered = false;  // the line had no TAB, or a TAB inside its LF, and was split before " ("
};

struct Corpus {
  std::string name;
  std::vector<Example> examples;
};

// Collapses runs of whitespace to single spaces and trims both ends.
std::string squeeze_whitespace(std::string_view text);

// Reads every line. Blank lines are skipped. A line without a TAB, or whose
// TAB stands inside the LF, is split before its first " (" with a warning; a line
// that still has no utterance or no LF is an error and is left out, never
// used silently. Works for any corpus, not only the robot one.
Corpus read_corpus(const SourceFile& source, DiagnosticList& diagnostics);

// A corrections file (TSV, '#' comments): LINE<TAB>PUBLISHED LF<TAB>CORRECTED LF<TAB>REASON.
// Each row replaces the LF of the example at LINE, but only if its published LF
// matches exactly, so a correction can never silently apply to the wrong line.
// A CORRECTED LF of "DROP" removes the example (unrecoverable lines).
struct Correction {
  int line = 0;
  std::string published;
  std::string corrected;
  std::string reason;
  int row_line = 0;  // where this row stands in the corrections file
};
std::vector<Correction> read_corrections(const SourceFile& source, DiagnosticList& diagnostics);
// Returns how many corrections were applied; mismatches are errors against `corrections_source`.
int apply_corrections(Corpus& corpus, const std::vector<Correction>& corrections,
                      const SourceFile& corrections_source, DiagnosticList& diagnostics);

}  // namespace nlbtc
