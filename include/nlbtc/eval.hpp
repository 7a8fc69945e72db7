// End-to-end scoring: natural-language commands against the trees they mean
// (`nlbtc score`). A command is right only when the BehaviorTree.CPP XML it
// compiles to equals the XML of its expected LF, element by element and
// attribute by attribute, numbers to 0.1% relative; a command that must be
// refused is right only when it is refused.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "nlbtc/schema.hpp"
#include "nlbtc/source.hpp"

namespace nlbtc::eval {

// Which expected column a row is scored against: the body frame of the schema.
enum class Frame { FLU, FRD };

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

}  // namespace nlbtc::eval
