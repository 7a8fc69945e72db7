#include <gtest/gtest.h>

#include <string>
#include <vector>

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

namespace nlbtc {
namespace {

TEST(SourceFile, CopiesShareTheTextAndOutliveTheOriginal) {
  Diagnostic kept;
  {
    const SourceFile file("m.lf", "( seq ( mvoe ) )\n");
    DiagnosticList diags(file);
    diags.error({{1, 9}, {1, 13}}, "unknown action \"mvoe\"");
    kept = diags.all().front();
  }
  EXPECT_EQ(render(kept), "m.lf:1:9: error: unknown action \"mvoe\"\n( seq ( mvoe ) )\n        ^~~~\n");
  EXPECT_FALSE(SourceFile().known());
}

TEST(DiagnosticList, EachDiagnosticKnowsItsFileAndNotesCanPointElsewhere) {
  const SourceFile commands("mission.txt", "say hi\nroll left then\n");
  const SourceFile decoded("<logical form of mission.txt:2>", "( seq ( move ( roll lambda ( $0 ( s0 ) ) ) ) )");
  DiagnosticList diags(commands);
  diags.error({{2, 1}, {2, 15}}, "could not bind the value of this command");
  diags.note(decoded, {{1, 35}, {1, 37}}, "s0 has no value in the command");
  DiagnosticList other;
  other.warning({{1, 1}, {1, 4}}, "unused");
  diags.append(other);  // a diagnostic without a file takes the list's
  EXPECT_EQ(diags.all()[2].file.name(), "mission.txt");
  EXPECT_EQ(render_all(diags),
            "mission.txt:2:1: error: could not bind the value of this command\n"
            "roll left then\n"
            "^~~~~~~~~~~~~~\n"
            "<logical form of mission.txt:2>:1:35: note: s0 has no value in the command\n"
            "( seq ( move ( roll lambda ( $0 ( s0 ) ) ) ) )\n"
            "                                  ^~\n"
            "mission.txt:1:1: warning: unused\n"
            "say hi\n"
            "^~~\n");
}

TEST(DiagnosticList, OrderByLineKeepsNotesWithTheirErrorAndSameLineOrder) {
  DiagnosticList diags;
  diags.error({{9, 1}, {9, 2}}, "before: stays first");
  diags.error({{6, 1}, {6, 2}}, "six");
  diags.error({{3, 4}, {3, 5}}, "three, reported first");
  diags.note({{1, 1}, {1, 2}}, "note of three, on line 1 of another text");
  diags.warning({{1, 2}, {1, 3}}, "one");
  diags.error({{3, 1}, {3, 2}}, "three, reported second");
  diags.order_by_line(1);
  std::vector<std::string> messages;
  for (const Diagnostic& d : diags.all()) messages.push_back(d.message);
  EXPECT_EQ(messages, (std::vector<std::string>{"before: stays first", "one", "three, reported first",
                                                "note of three, on line 1 of another text", "three, reported second",
                                                "six"}));
}

TEST(Render, WholeFileDiagnosticHasNoLocation) {
  DiagnosticList diags(SourceFile("e.txt", ""));
  diags.error({{0, 0}, {0, 0}}, "no commands");
  EXPECT_EQ(render_all(diags), "e.txt: error: no commands\n");
}

TEST(Render, ControlCharactersAreEscapedAndTheCaretFollows) {
  const SourceFile file("t.txt", "say \"\x1b[31mred\x07\" \xff ok\n");
  DiagnosticList diags(file);
  diags.error({{1, 5}, {1, 16}}, "bad string \"\x1b[31mred\x07\"\tand\nmore");
  diags.error({{1, 17}, {1, 18}}, "byte");
  EXPECT_EQ(render_all(diags),
            "t.txt:1:5: error: bad string \"\\x1b[31mred\\x07\"\\tand\\nmore\n"
            "say \"\\x1b[31mred\\x07\" \\xff ok\n"
            "    ^~~~~~~~~~~~~~~~~\n"
            "t.txt:1:17: error: byte\n"
            "say \"\\x1b[31mred\\x07\" \\xff ok\n"
            "                      ^~~~\n");
  EXPECT_EQ(printable("a\u0085b\u202ec \xc3\xa9"), "a\\u0085b\\u202ec \xc3\xa9");
  EXPECT_EQ(printable("\xc0\xafx"), "\\xc0\\xafx");  // an overlong '/' is two bad bytes
}

TEST(Render, CaretCountsCharactersNotBytes) {
  const SourceFile file("u.txt", "dites \xc3\xa9t\xc3\xa9 ok");
  Diagnostic d{Severity::Error, {{1, 7}, {1, 12}}, "here", file};
  EXPECT_EQ(render(d), "u.txt:1:7: error: here\ndites \xc3\xa9t\xc3\xa9 ok\n      ^~~\n");
}

TEST(Render, ErrorsAreCappedPerFileWithTheirNotes) {
  const SourceFile a("a.lf", "x\n");
  const SourceFile b("b.lf", "y\n");
  DiagnosticList diags;
  for (int i = 0; i < 23; ++i) {
    diags.error(a, {{1, 1}, {1, 2}}, "e" + std::to_string(i));
    diags.note(b, {{1, 1}, {1, 2}}, "n" + std::to_string(i));
  }
  diags.warning(a, {{1, 1}, {1, 2}}, "late");
  diags.error(b, {{1, 1}, {1, 2}}, "other file");
  const std::string out = render_all(diags, RenderOptions{2});
  EXPECT_EQ(out,
            "a.lf:1:1: error: e0\nx\n^\n"
            "b.lf:1:1: note: n0\ny\n^\n"
            "a.lf:1:1: error: e1\nx\n^\n"
            "b.lf:1:1: note: n1\ny\n^\n"
            "b.lf:1:1: error: other file\ny\n^\n"
            "\u2026 and 21 more errors and 1 warning in a.lf\n");
  EXPECT_EQ(render_all(diags).find("e20"), std::string::npos);
  EXPECT_NE(render_all(diags).find("e19"), std::string::npos);
  EXPECT_NE(render_all(diags).find("\u2026 and 3 more errors and 1 warning in a.lf\n"), std::string::npos);
  EXPECT_NE(render_all(diags, RenderOptions{0}).find("e22"), std::string::npos);
}

}  // namespace
}  // namespace nlbtc
