#include "nlbtc/eval.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string_view>

#include "nlbtc/codegen.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc::eval {
namespace {

constexpr std::size_t kFlu = static_cast<std::size_t>(Frame::FLU);
constexpr std::size_t kFrd = static_cast<std::size_t>(Frame::FRD);

// The expected trees are written without the <TreeNodesModel>, which
// same_tree skips anyway.
const XmlOptions kCompareXml{XmlFormat::V4, /*include_nodes_model=*/false};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

struct Column {
  std::string_view text;  // without surrounding blanks
  int column = 1;         // 1-based byte column of `text` in its line
  int end_column = 1;
};

std::vector<Column> split_columns(std::string_view line) {
  std::vector<Column> columns;
  std::size_t begin = 0;
  while (true) {
    const std::size_t tab = line.find('\t', begin);
    const std::size_t end = tab == std::string_view::npos ? line.size() : tab;
    std::size_t first = begin;
    while (first < end && is_space(line[first])) ++first;
    std::size_t last = end;
    while (last > first && is_space(line[last - 1])) --last;
    columns.push_back({line.substr(first, last - first), static_cast<int>(first) + 1, static_cast<int>(last) + 1});
    if (tab == std::string_view::npos) break;
    begin = tab + 1;
  }
  return columns;
}

bool is_lf_column(std::string_view text) { return text == kRefuse || (!text.empty() && text.front() == '('); }

SourceRange range_of(int line, const Column& column) {
  return {{line, column.column}, {line, std::max(column.end_column, column.column + 1)}};
}

// Parses and validates one expected LF where it stands in the file; the XML of
// its tree, or nullopt after reporting why it cannot be scored against.
std::optional<std::string> expected_tree(const std::string& file_name, int line, const Column& column,
                                         const Schema& schema, DiagnosticList& diagnostics) {
  SourceFile lf_source(file_name, std::string(column.text));
  DiagnosticList lf_diagnostics;
  const ast::Program program = parse_lf(lf_source, lf_diagnostics, ParseOptions{{line, column.column}});
  if (!lf_diagnostics.has_errors()) validate(program, schema, lf_diagnostics);
  for (const Diagnostic& d : lf_diagnostics.all()) {
    if (d.severity == Severity::Error) diagnostics.error(d.range, "in the expected tree: " + d.message);
    else if (d.severity == Severity::Warning) diagnostics.warning(d.range, "in the expected tree: " + d.message);
    else diagnostics.note(d.range, d.message);
  }
  if (lf_diagnostics.has_errors()) return std::nullopt;
  return emit_xml(program, schema, kCompareXml);
}

// One row, or nullopt after reporting what is wrong with it.
std::optional<Row> read_row(const std::string& file_name, int line_number, std::string_view line, const Schema& schema,
                            DiagnosticList& diagnostics) {
  const std::vector<Column> columns = split_columns(line);
  std::size_t flu = 1;
  while (flu < columns.size() && !is_lf_column(columns[flu].text)) ++flu;
  if (flu == columns.size()) {
    diagnostics.error(range_of(line_number, columns.back()),
                      "expected [category<TAB>]utterance<TAB>LF[<TAB>FRD LF], found no LF column (one that starts "
                      "with '(' or is REFUSE)");
    return std::nullopt;
  }
  if (flu > 2) {
    diagnostics.error(range_of(line_number, columns[flu - 1]),
                      "expected at most a category and an utterance before the LF, found " + std::to_string(flu) +
                          " columns");
    return std::nullopt;
  }
  if (columns.size() > flu + 2) {
    diagnostics.error(range_of(line_number, columns[flu + 2]),
                      "expected at most one column (the FRD LF) after the FLU LF, found " +
                          std::to_string(columns.size() - flu - 1));
    return std::nullopt;
  }
  Row row;
  row.line = line_number;
  if (flu == 2) row.category = std::string(columns[0].text);
  row.utterance = squeeze_whitespace(columns[flu - 1].text);
  if (row.utterance.empty() || (flu == 2 && row.category.empty())) {
    diagnostics.error(range_of(line_number, columns[row.utterance.empty() ? flu - 1 : 0]),
                      row.utterance.empty() ? "expected an utterance, found an empty column"
                                            : "expected a category, found an empty column");
    return std::nullopt;
  }

  const Column& flu_column = columns[flu];
  const bool refuse = flu_column.text == kRefuse;
  const bool has_frd = columns.size() == flu + 2;
  const Column& frd_column = has_frd ? columns[flu + 1] : flu_column;
  const bool frd_same = !has_frd || frd_column.text == kSameAsFlu;
  if (!frd_same && (frd_column.text == kRefuse) != refuse) {
    diagnostics.error(range_of(line_number, frd_column),
                      refuse ? "a command refused under FLU is refused under FRD too: expected REFUSE or =, found \"" +
                                   std::string(frd_column.text) + "\""
                             : "a command with a tree under FLU has one under FRD too: expected an LF or =, found "
                               "REFUSE");
    return std::nullopt;
  }
  row.expected_lf[kFlu] = std::string(flu_column.text);
  row.expected_lf[kFrd] = frd_same ? row.expected_lf[kFlu] : std::string(frd_column.text);
  if (refuse) return row;

  bool ok = true;
  row.expected_xml[kFlu] = expected_tree(file_name, line_number, flu_column, schema, diagnostics);
  ok = row.expected_xml[kFlu].has_value();
  if (frd_same) {
    row.expected_xml[kFrd] = row.expected_xml[kFlu];
  } else {
    row.expected_xml[kFrd] = expected_tree(file_name, line_number, frd_column, schema, diagnostics);
    ok = ok && row.expected_xml[kFrd].has_value();
  }
  if (!ok) return std::nullopt;
  return row;
}

std::optional<double> as_number(const char* text) {
  const std::string_view view(text);
  double value = 0;
  const auto [end, error] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (error != std::errc() || end != view.data() + view.size() || view.empty()) return std::nullopt;
  return value;
}

bool same_value(const char* expected, const char* got, double relative_tolerance) {
  if (std::string_view(expected) == got) return true;
  const std::optional<double> a = as_number(expected);
  const std::optional<double> b = as_number(got);
  if (!a || !b) return false;
  return std::fabs(*a - *b) <= relative_tolerance * std::max(std::fabs(*a), std::fabs(*b));
}

int attribute_count(const tinyxml2::XMLElement& element) {
  int count = 0;
  for (const tinyxml2::XMLAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) ++count;
  return count;
}

bool is_nodes_model(const tinyxml2::XMLElement& element) { return std::string_view(element.Name()) == "TreeNodesModel"; }

// The next child element that is part of a tree (not the <TreeNodesModel>).
const tinyxml2::XMLElement* next_tree_element(const tinyxml2::XMLElement* element) {
  while (element != nullptr && is_nodes_model(*element)) element = element->NextSiblingElement();
  return element;
}

bool same_element(const tinyxml2::XMLElement& expected, const tinyxml2::XMLElement& got, double relative_tolerance) {
  if (std::string_view(expected.Name()) != got.Name()) return false;
  if (attribute_count(expected) != attribute_count(got)) return false;
  for (const tinyxml2::XMLAttribute* a = expected.FirstAttribute(); a != nullptr; a = a->Next()) {
    const char* value = got.Attribute(a->Name());
    if (value == nullptr || !same_value(a->Value(), value, relative_tolerance)) return false;
  }
  const tinyxml2::XMLElement* e = next_tree_element(expected.FirstChildElement());
  const tinyxml2::XMLElement* g = next_tree_element(got.FirstChildElement());
  for (; e != nullptr && g != nullptr;
       e = next_tree_element(e->NextSiblingElement()), g = next_tree_element(g->NextSiblingElement())) {
    if (!same_element(*e, *g, relative_tolerance)) return false;
  }
  return e == nullptr && g == nullptr;
}

void append_compact(const tinyxml2::XMLElement& element, std::string& out) {
  out += element.Name();
  if (element.FirstAttribute() != nullptr) {
    out += '(';
    for (const tinyxml2::XMLAttribute* a = element.FirstAttribute(); a != nullptr; a = a->Next()) {
      if (a != element.FirstAttribute()) out += ' ';
      out += a->Name();
      out += '=';
      if (as_number(a->Value())) {
        out += a->Value();
      } else {
        out += '"';
        out += a->Value();
        out += '"';
      }
    }
    out += ')';
  }
  if (element.FirstChildElement() != nullptr) {
    out += "[";
    for (const tinyxml2::XMLElement* child = element.FirstChildElement(); child != nullptr;
         child = child->NextSiblingElement()) {
      out += ' ';
      append_compact(*child, out);
    }
    out += " ]";
  }
}

std::string percent(int part, int whole) {
  if (whole == 0) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", 100.0 * part / whole);
  return buffer;
}

std::string ratio(const Tally& tally) {
  return std::to_string(tally.right) + "/" + std::to_string(tally.total) + " = " + percent(tally.right, tally.total);
}

const char* frame_name(Frame frame) { return frame == Frame::FLU ? "FLU" : "FRD"; }

}  // namespace

ScoreSet read_score_set(const SourceFile& source, const Schema& schema, DiagnosticList& diagnostics) {
  ScoreSet set;
  set.name = source.name();
  const std::string& text = source.text();
  int line_number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    std::optional<Row> row = read_row(source.name(), line_number, line, schema, diagnostics);
    if (row) set.rows.push_back(std::move(*row));
    else ++set.rows_left_out;
  }
  return set;
}

bool same_tree(const std::string& expected_xml, const std::string& got_xml, double relative_tolerance) {
  tinyxml2::XMLDocument expected;
  tinyxml2::XMLDocument got;
  if (expected.Parse(expected_xml.c_str()) != tinyxml2::XML_SUCCESS) return false;
  if (got.Parse(got_xml.c_str()) != tinyxml2::XML_SUCCESS) return false;
  const tinyxml2::XMLElement* e = expected.RootElement();
  const tinyxml2::XMLElement* g = got.RootElement();
  return e != nullptr && g != nullptr && same_element(*e, *g, relative_tolerance);
}

std::string compact_tree(const std::string& xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS || document.RootElement() == nullptr) return {};
  std::vector<const tinyxml2::XMLElement*> trees;
  for (const tinyxml2::XMLElement* tree = document.RootElement()->FirstChildElement("BehaviorTree"); tree != nullptr;
       tree = tree->NextSiblingElement("BehaviorTree")) {
    trees.push_back(tree);
  }
  std::string out;
  for (const tinyxml2::XMLElement* tree : trees) {
    if (!out.empty()) out += "; ";
    const char* id = tree->Attribute("ID");
    const bool named = trees.size() > 1 || id == nullptr || std::string_view(id) != "MainTree";
    if (named) {
      out += id == nullptr ? "?" : id;
      out += ": ";
    }
    for (const tinyxml2::XMLElement* node = tree->FirstChildElement(); node != nullptr;
         node = node->NextSiblingElement()) {
      if (node != tree->FirstChildElement()) out += ' ';
      append_compact(*node, out);
    }
  }
  return out;
}

Report score(const ScoreSet& set, Frame frame, const CompileFn& compile) {
  Report report;
  report.name = set.name;
  report.frame = frame;
  report.rows_left_out = set.rows_left_out;
  std::map<std::string, std::size_t> category_index;
  const auto column = static_cast<std::size_t>(frame);
  for (const Row& row : set.rows) {
    Compiled compiled = compile(row.utterance, set.name);
    RowResult result;
    result.row = &row;
    result.refused = compiled.refused;
    result.reasons = std::move(compiled.errors);
    if (result.refused) {
      result.right = row.must_refuse();
    } else {
      result.got = compact_tree(compiled.xml);
      result.right = !row.must_refuse() && same_tree(*row.expected_xml[column], compiled.xml);
    }

    ++report.overall.total;
    report.overall.right += result.right ? 1 : 0;
    Tally& side = row.must_refuse() ? report.out_of_scope : report.in_scope_refused;
    ++side.total;
    side.right += result.refused ? 1 : 0;
    if (!row.category.empty()) {
      auto [it, inserted] = category_index.try_emplace(row.category, report.categories.size());
      if (inserted) report.categories.push_back({row.category, 0, 0});
      Tally& tally = report.categories[it->second];
      ++tally.total;
      tally.right += result.right ? 1 : 0;
    }
    report.results.push_back(std::move(result));
  }
  return report;
}

std::string format_report(const Report& report, bool list_misses) {
  std::ostringstream out;
  const auto column = static_cast<std::size_t>(report.frame);
  if (list_misses) {
    for (const RowResult& result : report.results) {
      if (result.right) continue;
      const Row& row = *result.row;
      out << report.name << ":" << row.line << ": ";
      if (!row.category.empty()) out << "[" << row.category << "] ";
      out << row.utterance << "\n";
      out << "  want: " << (row.must_refuse() ? std::string("refused") : compact_tree(*row.expected_xml[column])) << "\n";
      out << "  got:  " << (result.refused ? std::string("refused") : result.got) << "\n";
      for (const std::string& reason : result.reasons) out << "  error: " << reason << "\n";
    }
  }
  out << "fully right: " << ratio(report.overall) << " (" << frame_name(report.frame) << " trees)\n";
  std::size_t width = 0;
  for (const Tally& tally : report.categories) width = std::max(width, tally.category.size());
  for (const Tally& tally : report.categories) {
    out << "  " << tally.category << std::string(width - tally.category.size(), ' ') << "  " << ratio(tally) << "\n";
  }
  out << "out-of-scope commands refused: " << ratio(report.out_of_scope) << "\n";
  out << "in-scope commands wrongly refused: " << ratio(report.in_scope_refused) << "\n";
  if (report.rows_left_out > 0) {
    out << "rows left out (errors above): " << report.rows_left_out << "\n";
  }
  return out.str();
}

}  // namespace nlbtc::eval
