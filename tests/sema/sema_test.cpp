// Validation: each rule of sema.hpp with its exact rendered diagnostics
// (file:line:col, message, source line, caret), every error of a file together.
#include <gtest/gtest.h>

#include "diagnose.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "schema_fixture.hpp"

namespace nlbtc {
namespace {

struct SemaCase {
  const char* name;
  const char* lf;
  const char* expected;  // render_all of every diagnostic
};

using testing::diagnose;

const SemaCase kCases[] = {
    {"unknown_action",
     "( seq ( mvoe ( x lambda ( $0 ( s0 ) ) ) ) )",
     "case.lf:1:9: error: unknown action \"mvoe\"; did you mean \"move\"?\n"
         "( seq ( mvoe ( x lambda ( $0 ( s0 ) ) ) ) )\n"
         "        ^~~~\n"},
    {"unknown_action_no_match",
     "( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )",
     "case.lf:1:9: error: unknown action \"rotate\"; known actions: move, flatten, say, clean, bring, find, grab, goal, gate\n"
         "( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\n"
         "        ^~~~~~\n"},
    {"unknown_param_close",
     "( seq ( move ( rol lambda ( $0 ( s0 ) ) ) ) )",
     "case.lf:1:16: error: unknown parameter \"rol\" for action \"move\"; did you mean \"roll\"?\n"
         "( seq ( move ( rol lambda ( $0 ( s0 ) ) ) ) )\n"
         "               ^~~\n"},
    {"unknown_param_list",
     "( seq ( move ( rotate lambda ( $0 ( s0 ) ) ) ) )",
     "case.lf:1:16: error: unknown parameter \"rotate\" for action \"move\"; valid parameters: x, y, z, roll, pitch, yaw, or a direction: forward, back, left, right, up, down, turn_left, turn_right, pitch_up, pitch_down, roll_right, roll_left\n"
         "( seq ( move ( rotate lambda ( $0 ( s0 ) ) ) ) )\n"
         "               ^~~~~~\n"},
    {"param_on_no_param_action",
     "( seq ( gate ( x lambda ( $0 ( 1 ) ) ) ) )",
     "case.lf:1:16: error: unknown parameter \"x\" for action \"gate\": it takes no parameters\n"
         "( seq ( gate ( x lambda ( $0 ( 1 ) ) ) ) )\n"
         "               ^\n"},
    {"wrong_type_string_for_number",
     "( seq ( move ( x lambda ( $0 ( \"fast\" ) ) ) ) )",
     "case.lf:1:32: error: move.x expects a number, got \"fast\"\n"
         "( seq ( move ( x lambda ( $0 ( \"fast\" ) ) ) ) )\n"
         "                               ^~~~~~\n"},
    {"wrong_type_flatten",
     "( seq ( flatten ( num lambda ( $0 ( \"deep\" ) ) ) ) )",
     "case.lf:1:37: error: flatten.num expects a number, got \"deep\"\n"
         "( seq ( flatten ( num lambda ( $0 ( \"deep\" ) ) ) ) )\n"
         "                                    ^~~~~~\n"},
    {"duplicate_param",
     "( seq ( move ( x lambda ( $0 ( 1 ) ) ) ( x lambda ( $1 ( 2 ) ) ) ) )",
     "case.lf:1:42: error: duplicate parameter \"x\" for action \"move\"\n"
         "( seq ( move ( x lambda ( $0 ( 1 ) ) ) ( x lambda ( $1 ( 2 ) ) ) ) )\n"
         "                                         ^\n"
         "case.lf:1:16: note: first given here\n"
         "( seq ( move ( x lambda ( $0 ( 1 ) ) ) ( x lambda ( $1 ( 2 ) ) ) ) )\n"
         "               ^\n"},
    {"missing_required",
     "( seq ( say ) ( grab ) )",
     "case.lf:1:9: error: action \"say\" is missing required parameter \"words\"\n"
         "( seq ( say ) ( grab ) )\n"
         "        ^~~\n"
         "case.lf:1:17: error: action \"grab\" is missing required parameter \"val\"\n"
         "( seq ( say ) ( grab ) )\n"
         "                ^~~~\n"},
    {"move_without_params",
     "( seq ( move ) )",
     "case.lf:1:9: error: action \"move\" needs at least 1 parameter of: x, y, z, roll, pitch, yaw\n"
         "( seq ( move ) )\n"
         "        ^~~~\n"},
    {"empty_seq",
     "( seq ( seq ) ( fallback ) )",
     "case.lf:1:7: error: empty seq: it needs at least one child\n"
         "( seq ( seq ) ( fallback ) )\n"
         "      ^~~~~~~\n"
         "case.lf:1:15: error: empty fallback: it needs at least one child\n"
         "( seq ( seq ) ( fallback ) )\n"
         "              ^~~~~~~~~~~~\n"},
    {"run_undefined",
     "( subtree patrol ( gate ) ) ( seq ( run patrl ) ( run patrol ) )",
     "case.lf:1:41: error: run of undefined subtree \"patrl\"; did you mean \"patrol\"?\n"
         "( subtree patrol ( gate ) ) ( seq ( run patrl ) ( run patrol ) )\n"
         "                                        ^~~~~\n"},
    {"direct_recursion",
     "( subtree loop ( seq ( gate ) ( run loop ) ) ) ( run loop )",
     "case.lf:1:37: error: subtree \"loop\" is recursive: loop -> loop\n"
         "( subtree loop ( seq ( gate ) ( run loop ) ) ) ( run loop )\n"
         "                                    ^~~~\n"},
    {"indirect_recursion",
     "( subtree a ( run b ) ) ( subtree b ( seq ( run c ) ) ) ( subtree c ( run a ) ) ( run a )",
     "case.lf:1:75: error: subtree \"a\" is recursive: a -> b -> c -> a\n"
         "( subtree a ( run b ) ) ( subtree b ( seq ( run c ) ) ) ( subtree c ( run a ) ) ( run a )\n"
         "                                                                          ^\n"},
    {"duplicate_subtree",
     "( subtree p ( gate ) ) ( subtree p ( goal ) ) ( run p )",
     "case.lf:1:34: error: duplicate definition of subtree \"p\"\n"
         "( subtree p ( gate ) ) ( subtree p ( goal ) ) ( run p )\n"
         "                                 ^\n"
         "case.lf:1:11: note: first defined here\n"
         "( subtree p ( gate ) ) ( subtree p ( goal ) ) ( run p )\n"
         "          ^\n"},
    {"subtree_named_like_node",
     "( subtree Move ( gate ) ) ( subtree Sequence ( gate ) ) ( subtree MainTree ( gate ) ) ( subtree Line3 ( gate ) ) ( seq ( run Move ) ( run Sequence ) ( run MainTree ) ( run Line3 ) )",
     "case.lf:1:11: error: subtree name \"Move\" is the node ID of action \"move\"; choose another name\n"
         "( subtree Move ( gate ) ) ( subtree Sequence ( gate ) ) ( subtree MainTree ( gate ) ) ( subtree Line3 ( gate ) ) ( seq ( run Move ) ( run Sequence ) ( run MainTree ) ( run Line3 ) )\n"
         "          ^~~~\n"
         "case.lf:1:37: error: subtree name \"Sequence\" is a BehaviorTree.CPP built-in node; choose another name\n"
         "( subtree Move ( gate ) ) ( subtree Sequence ( gate ) ) ( subtree MainTree ( gate ) ) ( subtree Line3 ( gate ) ) ( seq ( run Move ) ( run Sequence ) ( run MainTree ) ( run Line3 ) )\n"
         "                                    ^~~~~~~~\n"
         "case.lf:1:67: error: subtree name \"MainTree\" is reserved for the main tree; choose another name\n"
         "( subtree Move ( gate ) ) ( subtree Sequence ( gate ) ) ( subtree MainTree ( gate ) ) ( subtree Line3 ( gate ) ) ( seq ( run Move ) ( run Sequence ) ( run MainTree ) ( run Line3 ) )\n"
         "                                                                  ^~~~~~~~\n"
         "case.lf:1:97: error: subtree name \"Line3\" is reserved for main trees (Line<N>); choose another name\n"
         "( subtree Move ( gate ) ) ( subtree Sequence ( gate ) ) ( subtree MainTree ( gate ) ) ( subtree Line3 ( gate ) ) ( seq ( run Move ) ( run Sequence ) ( run MainTree ) ( run Line3 ) )\n"
         "                                                                                                ^~~~~\n"},
    {"repeat_zero",
     "( repeat 0 ( gate ) )",
     "case.lf:1:10: error: repeat count must be a positive integer or -1 (forever), got 0\n"
         "( repeat 0 ( gate ) )\n"
         "         ^\n"},
    {"retry_negative",
     "( retry -2 ( gate ) )",
     "case.lf:1:9: error: retry count must be a positive integer or -1 (forever), got -2\n"
         "( retry -2 ( gate ) )\n"
         "        ^~\n"},
    {"lambda_mismatch",
     "( seq ( say ( words lambda ( $6 ( s5 ) ) ) ) )",
     "case.lf:1:30: warning: lambda variable $6 does not match placeholder s5; s5 is used\n"
         "( seq ( say ( words lambda ( $6 ( s5 ) ) ) ) )\n"
         "                             ^~\n"},
    {"unused_subtree",
     "( subtree spare ( gate ) ) ( goal )",
     "case.lf:1:11: warning: subtree \"spare\" is never run from a main tree\n"
         "( subtree spare ( gate ) ) ( goal )\n"
         "          ^~~~~\n"},
    {"braces_in_string",
     "( seq ( say ( words lambda ( $0 ( \"{secret}\" ) ) ) ) )",
     "case.lf:1:35: error: string \"{secret}\" contains '{' or '}', which BehaviorTree.CPP reads as a blackboard reference\n"
         "( seq ( say ( words lambda ( $0 ( \"{secret}\" ) ) ) ) )\n"
         "                                  ^~~~~~~~~~\n"},
    {"no_main_tree",
     "( subtree only ( gate ) )",
     "case.lf:1:1: error: no main tree: the input defines no top-level form outside a subtree\n"
         "( subtree only ( gate ) )\n"
         "^~~~~~~~~~~~~~~~~~~~~~~~~\n"},
    {"placeholder_passes_type_check",
     "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( flatten ( num lambda ( $1 ( s1 ) ) ) ) ( say ( words lambda ( $2 ( 3.5 ) ) ) ) )",
     ""},
    {"many_errors_together",
     "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )",
     "case.lf:1:9: error: unknown action \"mvoe\"; did you mean \"move\"?\n"
         "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )\n"
         "        ^~~~\n"
         "case.lf:1:41: error: move.x expects a number, got \"far\"\n"
         "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )\n"
         "                                        ^~~~~\n"
         "case.lf:1:55: error: unknown parameter \"q\" for action \"move\"; valid parameters: x, y, z, roll, pitch, yaw, or a direction: forward, back, left, right, up, down, turn_left, turn_right, pitch_up, pitch_down, roll_right, roll_left\n"
         "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )\n"
         "                                                      ^\n"
         "case.lf:1:83: error: action \"say\" is missing required parameter \"words\"\n"
         "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )\n"
         "                                                                                  ^~~\n"
         "case.lf:1:98: error: repeat count must be a positive integer or -1 (forever), got 0\n"
         "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )\n"
         "                                                                                                 ^\n"
         "case.lf:1:106: error: run of undefined subtree \"nowhere\"\n"
         "( seq ( mvoe ) ( move ( x lambda ( $0 ( \"far\" ) ) ) ( q lambda ( $1 ( 1 ) ) ) ) ( say ) ( repeat 0 ( run nowhere ) ) )\n"
         "                                                                                                         ^~~~~~~\n"},
};

TEST(Sema, EveryRuleReportsItsExactDiagnostics) {
  const Schema schema = testing::default_schema();
  for (const SemaCase& c : kCases) EXPECT_EQ(diagnose(c.lf, schema), c.expected) << c.name;
}

TEST(Sema, DiagnosticsPointIntoMultiLineFiles) {
  const Schema schema = testing::default_schema();
  EXPECT_EQ(diagnose("; a mission\n( seq\n  ( gate )\n\t( flaten ( num lambda ( $0 ( 2 ) ) ) ) )\n", schema),
            "case.lf:4:4: error: unknown action \"flaten\"; did you mean \"flatten\"?\n"
            "\t( flaten ( num lambda ( $0 ( 2 ) ) ) ) )\n"
            "\t  ^~~~~~\n");
}

TEST(Sema, ControlCharactersInStringsAreRejected) {
  const Schema schema = testing::default_schema();
  EXPECT_EQ(diagnose("( say ( words lambda ( $0 ( \"a\x01z\" ) ) ) )", schema),
            "case.lf:1:29: error: string contains a control character\n"
            "( say ( words lambda ( $0 ( \"a\\x01z\" ) ) ) )\n"
            "                            ^~~~~~~~\n");
}

TEST(Sema, StringsMustBeValidUtf8) {
  const Schema schema = testing::default_schema();
  EXPECT_EQ(diagnose("( say ( words lambda ( $0 ( \"caf\xc3\xa9 \xe6\xb0\xb4\" ) ) ) )", schema), "");
  for (const char* bad : {"\xff", "\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80"}) {
    const std::string lf = std::string("( say ( words lambda ( $0 ( \"") + bad + "\" ) ) ) )";
    EXPECT_NE(diagnose(lf, schema).find("error: string is not valid UTF-8"), std::string::npos) << lf;
  }
}

TEST(Sema, IntPortsNeedIntegerSpellings) {
  SourceFile schema_source("dive.xml",
                           "<root><TreeNodesModel><Action ID=\"Dive\">"
                           "<input_port name=\"depth\" type=\"int\"/></Action></TreeNodesModel></root>");
  DiagnosticList schema_diagnostics;
  const auto schema = load_schema(schema_source, schema_diagnostics);
  ASSERT_TRUE(schema.has_value());
  EXPECT_EQ(diagnose("( seq ( dive ( depth lambda ( $0 ( 3 ) ) ) ) ( dive ( depth lambda ( $0 ( -4 ) ) ) ) "
                     "( dive ( depth lambda ( $0 ( s0 ) ) ) ) )",
                     *schema),
            "");
  EXPECT_EQ(diagnose("( seq ( dive ( depth lambda ( $0 ( 2.5 ) ) ) ) ( dive ( depth lambda ( $0 ( \"x\" ) ) ) ) )",
                     *schema),
            "case.lf:1:36: error: dive.depth expects an integer, got 2.5\n"
            "( seq ( dive ( depth lambda ( $0 ( 2.5 ) ) ) ) ( dive ( depth lambda ( $0 ( \"x\" ) ) ) ) )\n"
            "                                   ^~~\n"
            "case.lf:1:77: error: dive.depth expects an integer, got \"x\"\n"
            "( seq ( dive ( depth lambda ( $0 ( 2.5 ) ) ) ) ( dive ( depth lambda ( $0 ( \"x\" ) ) ) ) )\n"
            "                                                                            ^~~\n");
}

TEST(Sema, EverySeedActionValidatesInItsSeedForm) {
  const Schema schema = testing::default_schema();
  EXPECT_EQ(diagnose("( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( flatten ( num lambda ( $1 ( s1 ) ) ) ) "
                     "( say ( words lambda ( $2 ( s2 ) ) ) ) ( clean ( obj lambda ( $3 ( s3 ) ) ) ) "
                     "( bring ( val lambda ( $4 ( s4 ) ) ) ) ( find ( val lambda ( $5 ( s5 ) ) ) ) "
                     "( grab ( val lambda ( $6 ( s6 ) ) ) ) ( goal ) ( gate ) ( clean ) )",
                     schema),
            "");
}

TEST(BindPlaceholders, ReplacesEachPlaceholderAndReportsMissingValues) {
  const Schema schema = testing::default_schema();
  SourceFile source("bind.lf",
                    "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ( s1 ) ) ) ) "
                    "( grab ( val lambda ( $2 ( s2 ) ) ) ) )");
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  ASSERT_FALSE(diagnostics.has_errors());
  const BoundValue values[] = {ast::Number{2.5, "2.5"}, ast::String{"hello"}};
  bind_placeholders(program, values, diagnostics);
  EXPECT_EQ(render_all(diagnostics, source),
            "bind.lf:1:109: error: placeholder s2 has no value (2 values were extracted)\n"
            "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ( s1 ) ) ) ) "
            "( grab ( val lambda ( $2 ( s2 ) ) ) ) )\n"
            "                                                                                                    "
            "        ^~\n");
  const auto& children = std::get<ast::Sequence>(program.forms[0].body->data).children;
  const auto& move = std::get<ast::Action>(children[0]->data);
  const auto& say = std::get<ast::Action>(children[1]->data);
  const auto& grab = std::get<ast::Action>(children[2]->data);
  EXPECT_EQ(std::get<ast::Number>(move.params[0].value.data), (ast::Number{2.5, "2.5"}));
  EXPECT_EQ(std::get<ast::String>(say.params[0].value.data).text, "hello");
  EXPECT_EQ(std::get<ast::Placeholder>(grab.params[0].value.data).index, 2);
}

TEST(BindPlaceholders, BoundValuesAreTypeCheckedByValidate) {
  const Schema schema = testing::default_schema();
  SourceFile source("bind.lf", "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ( s1 ) ) ) ) )");
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  const BoundValue values[] = {ast::String{"fast"}, ast::String{"{x}"}};
  bind_placeholders(program, values, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors());
  validate(program, schema, diagnostics);
  EXPECT_EQ(render_all(diagnostics, source),
            "bind.lf:1:32: error: move.x expects a number, got \"fast\"\n"
            "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ( s1 ) ) ) ) )\n"
            "                               ^~\n"
            "bind.lf:1:71: error: string \"{x}\" contains '{' or '}', which BehaviorTree.CPP reads as a blackboard "
            "reference\n"
            "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ( s1 ) ) ) ) )\n"
            "                                                                      ^~\n");
}

}  // namespace
}  // namespace nlbtc
