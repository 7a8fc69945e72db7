// End-to-end scoring: natural-language commands against the trees they mean
// (`nlbtc score`). A command is right only when the BehaviorTree.CPP XML it
// compiles to equals the XML of its expected LF, element by element and
// attribute by attribute, numbers to 0.1% relative; a command that must be
// refused is right only when it is refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "nlbtc/dataset.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::eval {

// Which expected column a row is scored against: the body frame of the schema
// (Schema::frame(), nlbtc_frame), or the one asked for.
using nlbtc::Frame;

// Scoring file, one row a line; blank lines and lines starting with '#' are skipped:
//   [category<TAB>]utterance<TAB>FLU LF[<TAB>FRD LF]
// The first column from the second on that starts with '(' or is REFUSE is the
// FLU column, so a category column is optional (and an utterance in the second
// column must not start with '('). FRD "=" means the same tree as
// FLU; a row without an FRD column is scored against its FLU LF in both frames.
// REFUSE (in both LF columns) means the command must be refused.
inline constexpr const char* kRefuse = "REFUSE";
inline constexpr const char* kSameAsFlu = "=";

struct Row {
  int line = 0;
  std::string category;  // empty when the file has no category column
  std::string utterance;
  // Expected XML per frame (index by Frame); nullopt: the command must be refused.
  std::optional<std::string> expected_xml[2];
  std::string expected_lf[2];  // as written in the file, for the error listing
  bool must_refuse() const { return !expected_xml[0].has_value(); }
};

struct ScoreSet {
  std::string name;
  std::vector<Row> rows;
  int rows_left_out = 0;  // malformed rows, reported in the diagnostics
};

// Reads a scoring file. Every expected LF is parsed where it stands in the file
// and validated against `schema`; a malformed row or LF is a located error
// (FILE:LINE:COL) and the row is left out, never scored against a wrong tree.
ScoreSet read_score_set(const SourceFile& source, const Schema& schema, DiagnosticList& diagnostics);

// What the compiler under test made of one utterance.
struct Compiled {
  bool refused = false;             // an error, or no tree at all
  std::string xml;                  // BehaviorTree.CPP XML of the tree, when not refused
  std::vector<std::string> errors;  // the compiler's error messages
};

// The compiler under test (the model, the text stage, sema ...): one utterance
// in, named `source_name` for its diagnostics. Passing it in keeps this stage
// free of the model, and lets tests score a controlled fake.
using CompileFn = std::function<Compiled(const std::string& utterance, const std::string& source_name)>;

struct RowResult {
  const Row* row = nullptr;
  bool right = false;
  bool refused = false;
  std::string got;                   // compact tree (compact_tree), empty when refused
  std::vector<std::string> reasons;  // the compiler's error messages
};

struct Tally {
  std::string category;
  int right = 0;
  int total = 0;
};

struct Report {
  std::string name;
  Frame frame = Frame::FLU;
  std::vector<RowResult> results;   // in file order
  std::vector<Tally> categories;    // in order of first appearance; empty without a category column
  Tally overall;
  Tally out_of_scope;               // REFUSE rows; right = refused
  Tally in_scope_refused;           // in-scope rows; right = wrongly refused
  int rows_left_out = 0;
};

// Compiles every row and compares. Deterministic when `compile` is.
Report score(const ScoreSet& set, Frame frame, const CompileFn& compile);

// The report as `nlbtc score` prints it: with `list_misses`, first every row
// that came out wrong (FILE:LINE, utterance, wanted and got trees, reasons),
// then the totals, by category, and both sides of refusal.
std::string format_report(const Report& report, bool list_misses);

// The XML of a program with the frame decided, in one line for reading:
// Sequence[ Move(x=3) Find(val="red buoy") ]; trees other than MainTree are
// prefixed with their ID. Empty for XML that does not parse.
std::string compact_tree(const std::string& xml);

// Element by element, attribute by attribute; attribute values equal as
// strings or, when both are numbers, to `relative_tolerance` of the larger.
// <TreeNodesModel> is left out: it only restates which actions the trees use.
bool same_tree(const std::string& expected_xml, const std::string& got_xml, double relative_tolerance = 1e-3);

// ---------------------------------------------------------------------------
// Corpora of utterance<TAB>LF pairs: reading them with their corrections,
// linting them (`nlbtc check`), splitting off a dev set (`nlbtc train`) and
// measuring a model's exact match on them (`nlbtc eval`).

// Reads `corpus` and, when `corrections` is given, applies its rows. Every
// problem goes to `diagnostics` against its own file; `applied` (if given)
// receives the number of corrections applied.
Corpus read_corrected_corpus(const SourceFile& corpus, const SourceFile* corrections, DiagnosticList& diagnostics,
                             int* applied = nullptr);

// What `nlbtc check` counts. Each LF is parsed where it stands (a published
// one in the corpus, a corrected one in its row of the corrections file) and
// validated against the schema; tokens glued to parentheses ("(s0") are errors
// because dataset LFs are split on whitespace.
struct LintReport {
  std::size_t examples = 0;
  std::size_t malformed = 0;     // do not parse
  std::size_t off_schema = 0;    // parse, fail validation
  std::size_t with_warnings = 0;
  std::size_t tab_damaged = 0;   // lines whose TAB was missing or inside the LF, recovered
  std::size_t unusable = 0;      // lines left out
  bool corrections_failed = false;  // a corrections row did not apply: nothing else was checked
  int corrections_applied = 0;
  bool clean() const { return !corrections_failed && malformed + off_schema + unusable == 0; }
};
LintReport lint_corpus(const SourceFile& corpus, const SourceFile* corrections, const Schema& schema,
                       DiagnosticList& diagnostics);
// "FILE: N example(s); M malformed, O off-schema, W with warnings, T TAB-damaged line(s) recovered, U unusable line(s)\n"
std::string format_lint_summary(const std::string& corpus_name, const LintReport& report);

// Indices 0..count-1 in a seeded shuffle (reproducible, independent of the
// trainer's seed), cut into the first round(fraction * count) -- the dev set
// -- and the rest, each in shuffled order.
struct Split {
  std::vector<std::size_t> dev;
  std::vector<std::size_t> train;
};
Split dev_split(std::size_t count, double fraction, std::uint64_t seed);

// A model under test: the predicted LF of one (already anonymised) utterance,
// tokens separated by single spaces; empty when nothing was decoded.
using DecodeFn = std::function<std::string(const std::string& utterance)>;

struct ExactMatchReport {
  struct Hits {
    std::size_t right = 0;
    std::size_t total = 0;
  };
  Hits overall;
  Hits compiles;              // predictions that parse and validate under the schema
  bool robot_corpus = false;  // some gold LF compiles: the corpus is in the robot LF language
  std::map<int, Hits> by_actions;  // children of the gold's top-level seq
  std::map<int, Hits> by_length;   // gold tokens / 10, rounded up ("1-10", "11-20", ...)
  std::map<int, std::string> predictions;  // corpus line -> prediction
  std::string misses;  // "FILE:LINE: miss" blocks, when asked for
};
// Compares each prediction with the gold LF token for token (whitespace
// normalised). Deterministic when `decode` is.
// Whether `lf` parses as a robot LF and validates under `schema`.
bool compiles_under(const Schema& schema, const std::string& lf);

ExactMatchReport exact_match(const Corpus& corpus, const Schema& schema, const DecodeFn& decode, bool list_misses);
// What `nlbtc eval` prints: the misses (if listed), exact match, the compile
// rate (or why it does not apply) and the breakdown by actions or by length.
std::string format_exact_match(const ExactMatchReport& report);
// One prediction per line of a corpus of `line_count` lines, so they line up
// with it; lines that held no example stay empty.
std::string predictions_by_line(const ExactMatchReport& report, int line_count);

}  // namespace nlbtc::eval
