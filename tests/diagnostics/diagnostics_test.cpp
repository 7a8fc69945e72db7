#include <gtest/gtest.h>

#include "nlbtc/source.hpp"

namespace nlbtc {
namespace {

TEST(SourceFile, LinesWithoutNewlines) {
  SourceFile file("f", "one\r\ntwo\n\nfour");
  EXPECT_EQ(file.line(1), "one");
  EXPECT_EQ(file.line(2), "two");
  EXPECT_EQ(file.line(3), "");
  EXPECT_EQ(file.line(4), "four");
  EXPECT_EQ(file.line(5), "");
  EXPECT_EQ(file.line(0), "");
}

TEST(Render, GccStyleWithCaretUnderRange) {
  SourceFile file("mission.lf", "( seq\n  ( mvoe ) )\n");
  DiagnosticList diags;
  diags.error({{2, 5}, {2, 9}}, "unknown action \"mvoe\"; did you mean \"move\"?");
  diags.note({{1, 1}, {1, 2}}, "in this sequence");
  EXPECT_EQ(render_all(diags, file),
            "mission.lf:2:5: error: unknown action \"mvoe\"; did you mean \"move\"?\n"
            "  ( mvoe ) )\n"
            "    ^~~~\n"
            "mission.lf:1:1: note: in this sequence\n"
            "( seq\n"
            "^\n");
  EXPECT_EQ(diags.error_count(), 1u);
}

TEST(Render, CaretKeepsTabsAligned) {
  SourceFile file("d.tsv", "say s0\t( seq (s0 )");
  Diagnostic d{Severity::Warning, {{1, 14}, {1, 17}}, "token"};
  EXPECT_EQ(render(d, file), "d.tsv:1:14: warning: token\nsay s0\t( seq (s0 )\n      \t      ^~~\n");
}

TEST(Render, RangeBeyondLineIsClamped) {
  SourceFile file("f", "ab");
  Diagnostic d{Severity::Error, {{1, 3}, {1, 40}}, "unexpected end of input"};
  EXPECT_EQ(render(d, file), "f:1:3: error: unexpected end of input\nab\n  ^\n");
}

}  // namespace
}  // namespace nlbtc
