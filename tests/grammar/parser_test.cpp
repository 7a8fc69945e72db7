#include <gtest/gtest.h>

#include <string>

#include "nlbtc/parser.hpp"

namespace nlbtc {
namespace {

// Built with append: GCC 12's -Wrestrict misfires on chains of operator+.
template <typename... Parts>
void put(std::string& out, const Parts&... parts) {
  (out.append(parts), ...);
}

std::string at(const SourceRange& r) {
  std::string out;
  put(out, std::to_string(r.begin.line), ":", std::to_string(r.begin.column), "-", std::to_string(r.end.line), ":",
      std::to_string(r.end.column));
  return out;
}

std::string dump_value(const ast::Value& value) {
  std::string out;
  if (const auto* p = std::get_if<ast::Placeholder>(&value.data)) {
    put(out, "s", std::to_string(p->index));
  } else if (const auto* n = std::get_if<ast::Number>(&value.data)) {
    put(out, "number ", n->spelling, "=", std::to_string(n->value));
  } else {
    put(out, "string [", std::get<ast::String>(value.data).text, "]");
  }
  return out;
}

void dump_node(const ast::Node& node, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  const auto children = [&](const char* kind, const std::vector<ast::NodePtr>& nodes) {
    put(out, pad, kind, " ", at(node.range), "\n");
    for (const auto& child : nodes) dump_node(*child, indent + 1, out);
  };
  if (const auto* s = std::get_if<ast::Sequence>(&node.data)) return children("seq", s->children);
  if (const auto* f = std::get_if<ast::Fallback>(&node.data)) return children("fallback", f->children);
  const auto decorator = [&](const char* kind, const auto& d) {
    put(out, pad, kind, " ", std::to_string(d.count), " @", at(d.count_range), " ", at(node.range), "\n");
    dump_node(*d.child, indent + 1, out);
  };
  if (const auto* r = std::get_if<ast::Repeat>(&node.data)) return decorator("repeat", *r);
  if (const auto* r = std::get_if<ast::Retry>(&node.data)) return decorator("retry", *r);
  if (const auto* c = std::get_if<ast::SubTreeCall>(&node.data)) {
    put(out, pad, "run ", c->name, " @", at(c->name_range), " ", at(node.range), "\n");
    return;
  }
  const auto& action = std::get<ast::Action>(node.data);
  put(out, pad, "action ", action.name, " @", at(action.name_range), " ", at(node.range), "\n");
  for (const ast::Param& p : action.params) {
    put(out, pad, "  param ", p.name, " @", at(p.name_range), " $", std::to_string(p.lambda_index), " @",
        at(p.lambda_range), " ", dump_value(p.value), " @", at(p.value.range), " ", at(p.range), "\n");
  }
}

std::string dump(const ast::Program& program) {
  std::string out;
  for (const ast::Form& form : program.forms) {
    out += "form";
    if (form.subtree_name) put(out, " subtree ", *form.subtree_name, " @", at(form.name_range));
    put(out, " ", at(form.range), "\n");
    dump_node(*form.body, 1, out);
  }
  return out;
}

struct Parsed {
  ast::Program program;
  std::string diagnostics;
};

Parsed parse(const std::string& text, ParseOptions options = {}) {
  const SourceFile source("t.lf", text);
  DiagnosticList diagnostics;
  Parsed parsed{parse_lf(source, diagnostics, options), {}};
  parsed.diagnostics = render_all(diagnostics, source);
  return parsed;
}

TEST(Parser, SeedFormWithExactRanges) {
  //                     1         2         3         4
  //            1234567890123456789012345678901234567890123456
  const Parsed p = parse("( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )");
  EXPECT_EQ(p.diagnostics, "");
  EXPECT_EQ(dump(p.program),
            "form 1:1-1:44\n"
            "  seq 1:1-1:44\n"
            "    action move @1:9-1:13 1:7-1:42\n"
            "      param x @1:16-1:17 $0 @1:27-1:29 s0 @1:32-1:34 1:14-1:40\n");
}

TEST(Parser, StartPositionShiftsEveryRange) {
  const Parsed p = parse("( seq ( gate )\n  ( goal ) )", ParseOptions{SourcePosition{7, 40}});
  EXPECT_EQ(dump(p.program),
            "form 7:40-8:13\n"
            "  seq 7:40-8:13\n"
            "    action gate @7:48-7:52 7:46-7:54\n"
            "    action goal @8:5-8:9 8:3-8:11\n");
}

TEST(Parser, ValuesNumbersAndStrings) {
  const Parsed p = parse(
      "( seq ( move ( x lambda ( $0 ( -3 ) ) ) ( y lambda ( $1 ( +2.5 ) ) ) ( z lambda ( $2 ( .5 ) ) ) )\n"
      "  ( say ( words lambda ( $0 ( \"gate \\\"passed\\\" \\\\ ok\" ) ) ) ) )");
  EXPECT_EQ(p.diagnostics, "");
  EXPECT_EQ(dump(p.program),
            "form 1:1-2:64\n"
            "  seq 1:1-2:64\n"
            "    action move @1:9-1:13 1:7-1:98\n"
            "      param x @1:16-1:17 $0 @1:27-1:29 number -3=-3.000000 @1:32-1:34 1:14-1:40\n"
            "      param y @1:43-1:44 $1 @1:54-1:56 number +2.5=2.500000 @1:59-1:63 1:41-1:69\n"
            "      param z @1:72-1:73 $2 @1:83-1:85 number .5=0.500000 @1:88-1:90 1:70-1:96\n"
            "    action say @2:5-2:8 2:3-2:62\n"
            "      param words @2:11-2:16 $0 @2:26-2:28 string [gate \"passed\" \\ ok] @2:31-2:54 2:9-2:60\n");
}

TEST(Parser, NestingDecoratorsSubtreesAndSeveralForms) {
  const Parsed p = parse(
      "; a hand-written mission\n"
      "( subtree approach ( fallback ( find ( val lambda ( $0 ( s0 ) ) ) ) ( gate ) ) )\n"
      "( seq ( repeat 3 ( run approach ) ) ( retry -2 ( seq ) ) )\n");
  EXPECT_EQ(p.diagnostics, "");
  EXPECT_EQ(dump(p.program),
            "form subtree approach @2:11-2:19 2:1-2:81\n"
            "  fallback 2:20-2:79\n"
            "    action find @2:33-2:37 2:31-2:68\n"
            "      param val @2:40-2:43 $0 @2:53-2:55 s0 @2:58-2:60 2:38-2:66\n"
            "    action gate @2:71-2:75 2:69-2:77\n"
            "form 3:1-3:59\n"
            "  seq 3:1-3:59\n"
            "    repeat 3 @3:16-3:17 3:7-3:36\n"
            "      run approach @3:24-3:32 3:18-3:34\n"
            "    retry -2 @3:45-3:47 3:37-3:57\n"
            "      seq 3:48-3:55\n");
}

TEST(Parser, ActionWithoutParametersAndEmptySeqParse) {
  const Parsed p = parse("( seq ) ( gate )");
  EXPECT_EQ(p.diagnostics, "");
  EXPECT_EQ(dump(p.program), "form 1:1-1:8\n  seq 1:1-1:8\nform 1:9-1:17\n  action gate @1:11-1:15 1:9-1:17\n");
}

TEST(Parser, EveryBrokenFormIsReportedAndLeftOut) {
  const Parsed p = parse(
      "( seq ( move ( lambda ( $0 ( s0 ) ) ) ) )\n"
      "( seq ( gate ) )\n"
      "( seq ( say ( words lambda ( $0 ( \"a\\q\" ) ) ) ) )\n"
      "( seq ( clean ( obj ( $0 ( s0 ) ) ) ) )\n"
      "( goal )\n"
      "( seq ( gate )\n");
  EXPECT_EQ(p.diagnostics,
            "t.lf:1:16: error: expected identifier, found \"lambda\"\n"
            "( seq ( move ( lambda ( $0 ( s0 ) ) ) ) )\n"
            "               ^~~~~~\n"
            "t.lf:3:37: error: unknown escape sequence '\\q' in string (only \\\" and \\\\ are allowed)\n"
            "( seq ( say ( words lambda ( $0 ( \"a\\q\" ) ) ) ) )\n"
            "                                    ^~\n"
            "t.lf:4:21: error: expected \"lambda\", found \"(\"\n"
            "( seq ( clean ( obj ( $0 ( s0 ) ) ) ) )\n"
            "                    ^\n"
            "t.lf:6:15: error: expected \"(\" or \")\", found end of input\n"
            "( seq ( gate )\n"
            "              ^\n");
  EXPECT_EQ(dump(p.program),
            "form 2:1-2:17\n  seq 2:1-2:17\n    action gate @2:9-2:13 2:7-2:15\n"
            "form 5:1-5:9\n  action goal @5:3-5:7 5:1-5:9\n");
}

TEST(Parser, BrokenChildrenOfOneFormAreEachReported) {
  const SourceFile source("t.lf", "( seq ( move ( lambda ) ) ( gate ) ( retry ( gate ) ) )\n( goal )");
  DiagnosticList diagnostics;
  const ast::Program program = parse_lf(source, diagnostics);
  ASSERT_EQ(diagnostics.all().size(), 2u);
  EXPECT_EQ(diagnostics.all()[0].range, (SourceRange{{1, 16}, {1, 22}}));
  EXPECT_EQ(diagnostics.all()[0].message, "expected identifier, found \"lambda\"");
  EXPECT_EQ(diagnostics.all()[1].range, (SourceRange{{1, 44}, {1, 45}}));
  EXPECT_EQ(diagnostics.all()[1].message, "expected integer, found \"(\"");
  // The broken form is left out, the next one is kept.
  ASSERT_EQ(program.forms.size(), 1u);
  EXPECT_EQ(program.forms[0].range.begin, (SourcePosition{2, 1}));
}

TEST(Parser, DeepNestingIsAnErrorNotACrash) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "( seq ";
  const Parsed p = parse(text + "( gate )" + std::string(5000, ')') + " ( gate )");
  EXPECT_EQ(p.diagnostics.substr(0, p.diagnostics.find('\n')),
            "t.lf:1:1201: error: nesting too deep (more than 200 levels of parentheses)");
  ASSERT_EQ(p.program.forms.size(), 1u);
  EXPECT_EQ(dump(p.program), "form 1:35010-1:35018\n  action gate @1:35012-1:35016 1:35010-1:35018\n");
}

TEST(Parser, CountOverflowIsLocated) {
  const Parsed p = parse("( repeat 99999999999999999999 ( gate ) )");
  EXPECT_EQ(p.diagnostics,
            "t.lf:1:10: error: count \"99999999999999999999\" is out of range\n"
            "( repeat 99999999999999999999 ( gate ) )\n"
            "         ^~~~~~~~~~~~~~~~~~~~\n");
  EXPECT_TRUE(p.program.forms.empty());
}

TEST(Parser, SameStructureIgnoresRangesOnly) {
  const Parsed a = parse("( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) ( repeat 2 ( gate ) ) )");
  const Parsed b = parse("(seq(move(x lambda($0(2.5))))\n(repeat 2 (gate)))");
  const Parsed c = parse("( seq ( move ( x lambda ( $0 ( 2.50 ) ) ) ) ( repeat 2 ( gate ) ) )");
  const Parsed d = parse("( seq ( move ( x lambda ( $1 ( 2.5 ) ) ) ) ( repeat 2 ( gate ) ) )");
  const Parsed e = parse("( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) ( repeat 3 ( gate ) ) )");
  const Parsed f = parse("( fallback ( move ( x lambda ( $0 ( 2.5 ) ) ) ) ( repeat 2 ( gate ) ) )");
  EXPECT_TRUE(ast::same_structure(a.program, b.program));
  EXPECT_FALSE(ast::same_structure(a.program, c.program));  // spelling is part of the value
  EXPECT_FALSE(ast::same_structure(a.program, d.program));
  EXPECT_FALSE(ast::same_structure(a.program, e.program));
  EXPECT_FALSE(ast::same_structure(a.program, f.program));
}

}  // namespace
}  // namespace nlbtc
