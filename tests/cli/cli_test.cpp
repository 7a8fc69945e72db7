// End-to-end tests of the nlbtc binary: exit codes, stdin, atomic -o, check.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nlbtc/io.hpp"
#include "../support/scratch_dir.hpp"

namespace {

using nlbtc::test::RunResult;

class Cli : public nlbtc::test::ScratchDirTest {
 protected:
  Cli() : ScratchDirTest("cli") {}

  // Runs nlbtc with `args` (already shell-quoted), stdin from `stdin_text`.
  RunResult run(const std::string& args, const std::string& stdin_text = "") const {
    const std::string in = write("stdin.txt", stdin_text);
    return capture(std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc " + args + " <" + in);
  }

  // The first line `nlbtc eval [flags] --model MODEL CORPUS` prints ("exact match: ..."), or its error.
  std::string exact_match(const std::string& model, const std::string& corpus, const std::string& flags = "") const {
    const RunResult r = run("eval " + flags + " --model " + model + " " + corpus);
    if (r.exit_code != 0) return "exit " + std::to_string(r.exit_code) + ": " + r.err;
    return r.out.substr(0, r.out.find('\n'));
  }
};

const char* kGoodLf = "( seq ( move ( x lambda ( $0 ( 2.5 ) ) ) ) ( say ( words lambda ( $0 ( \"gate passed\" ) ) ) ) )\n";

TEST_F(Cli, LfFromStdinToXml) {
  const RunResult r = run("--lf -", kGoodLf);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("<Move x=\"2.5\"/>"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<Say words=\"gate passed\"/>"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, TwoRunsAreByteIdentical) {
  const std::string lf = write("m.lf", kGoodLf);
  EXPECT_EQ(run("--lf " + lf + " -o " + path("a.xml")).exit_code, 0);
  EXPECT_EQ(run("--lf " + lf + " -o " + path("b.xml")).exit_code, 0);
  const std::string a = nlbtc::read_file(path("a.xml"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, nlbtc::read_file(path("b.xml")));
}

TEST_F(Cli, ErrorsLeaveExistingOutputUntouched) {
  const std::string out = write("out.xml", "previous mission\n");
  const std::string lf = write("bad.lf", std::string(kGoodLf) + "( seq ( mvoe ( x lambda ( $0 ( 1 ) ) ) ) )\n");
  const RunResult r = run("--lf " + lf + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(lf + ":2:9: error: unknown action \"mvoe\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing written"), std::string::npos) << r.err;
  EXPECT_EQ(nlbtc::read_file(out), "previous mission\n");
}

TEST_F(Cli, KeepGoingWritesTheGoodFormsAndExitsOne) {
  const std::string out = path("out.xml");
  const std::string lf = write("bad.lf", std::string(kGoodLf) + "( seq ( mvoe ) )\n( seq ( gate ) )\n");
  const RunResult r = run("--lf " + lf + " --keep-going -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  const std::string xml = nlbtc::read_file(out);
  EXPECT_NE(xml.find("<Move x=\"2.5\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Gate/>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("mvoe"), std::string::npos) << xml;
}

TEST_F(Cli, EveryErrorOfTheFileIsReported) {
  const std::string lf = write("bad.lf", "( seq ( mvoe ) )\n( seq ( say ( wrds lambda ( $0 ( \"x\" ) ) ) ) )\n( seq ( move\n");
  const RunResult r = run("--lf " + lf);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(lf + ":1:9: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(lf + ":2:15: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(lf + ":3:13: error: expected \"(\" or \")\", found end of input"), std::string::npos) << r.err;
}

TEST_F(Cli, UsageAndIoErrorsExitTwo) {
  EXPECT_EQ(run("--lf " + path("missing.lf")).exit_code, 2);
  EXPECT_EQ(run("--lf - --emit yaml", kGoodLf).exit_code, 2);
  EXPECT_EQ(run("--lf - -o " + path("no/such/dir/out.xml"), kGoodLf).exit_code, 2);
  const RunResult r = run("--lf - --schema " + path("missing.xml"), kGoodLf);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path("missing.xml") + ": cannot open"), std::string::npos) << r.err;
}

TEST_F(Cli, EmitFormsAllWork) {
  for (const char* emit : {"ast", "lf", "dot", "xml"}) {
    const RunResult r = run(std::string("--lf - --emit ") + emit, kGoodLf);
    EXPECT_EQ(r.exit_code, 0) << emit << ": " << r.err;
    EXPECT_FALSE(r.out.empty()) << emit;
  }
  EXPECT_EQ(run("--lf - --emit lf", kGoodLf).out, kGoodLf);
}

TEST_F(Cli, DamagedModelIsAClearErrorNotACrash) {
  const std::string empty = write("empty.nlbtc", "");
  RunResult r = run("- --model " + empty, "say hi\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: " + empty + ": empty file, not an nlbtc model\n");
  const std::string shipped = nlbtc::read_file(std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc");
  const std::string truncated = write("truncated.nlbtc", shipped.substr(0, 1000));
  r = run("- --model " + truncated, "say hi\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: " + truncated + ": truncated (1000 of " + std::to_string(shipped.size()) + " bytes)\n");
}

TEST_F(Cli, UtterancesFromStdinUseTheShippedModel) {
  const RunResult r = run("- --emit lf", "Say \"hello\" then flatten 2.5\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "( seq ( say ( words lambda ( $0 ( \"hello\" ) ) ) ) ( flatten ( num lambda ( $1 ( 2.5 ) ) ) ) )\n");
}

TEST_F(Cli, CheckFindsEveryBrokenLineOfADataset) {
  const std::string tsv = write("d.tsv",
                                "move s0 in the x direction\t( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                                "say s0\t( seq ( say ( words lambda ( $0 (s0 ) ) ) ) )\n"
                                "rotate s0 degrees\t( seq ( rotate ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                                "do gate ( seq ( gate ) )\n");
  const RunResult r = run("check " + tsv);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, tsv + ": 4 example(s); 1 malformed, 1 off-schema, 0 with warnings, 1 TAB-damaged line(s) recovered, 0 unusable line(s)\n");
  EXPECT_NE(r.err.find(tsv + ":2:40: error: token \"(s0\" is not separated by spaces"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(tsv + ":3:27: error: unknown action \"rotate\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(tsv + ":4:9: warning: line has no TAB"), std::string::npos) << r.err;
}

// Issue 9's rough edges, each tried as a new user would.
TEST_F(Cli, KeepGoingOnCommandsWritesTheLinesThatCompiled) {
  const std::string txt = write("m.txt", "say \"one\"\nsay \"\nfind the red buoy\n");
  const RunResult r = run(txt + " --keep-going --emit lf");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out,
            "( seq ( say ( words lambda ( $0 ( \"one\" ) ) ) ) )\n"
            "( seq ( find ( val lambda ( $0 ( \"red buoy\" ) ) ) ) )\n");
  EXPECT_EQ(r.err, txt + ":2:5: error: unterminated quoted string starting at column 5\nsay \"\n    ^\n");
}

TEST_F(Cli, OutputNamingTheInputIsRefused) {
  const std::string txt = write("m.txt", "say \"one\"\n");
  const RunResult r = run(txt + " -o " + txt);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: -o " + txt + " names the input file " + txt +
                       "; writing there would destroy it (choose another output)\n");
  EXPECT_EQ(nlbtc::read_file(txt), "say \"one\"\n");
  const std::string lf = write("m.lf", kGoodLf);
  EXPECT_EQ(run("--lf " + lf + " -o " + path(".") + "/m.lf").exit_code, 2);
  EXPECT_EQ(nlbtc::read_file(lf), kGoodLf);
}

TEST_F(Cli, EmptyOrCommentsOnlyFileSaysSo) {
  const std::string txt = write("e.txt", "# just a comment\n\n");
  const RunResult r = run(txt);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, txt + ": error: no commands: the input is empty or holds only blank lines and # comments\n"
                         "nlbtc: 1 error(s); nothing written\n");
  const RunResult empty = run("-");
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_EQ(empty.err, "<stdin>: error: no commands: the input is empty or holds only blank lines and # comments\n"
                       "nlbtc: 1 error(s); nothing written\n");
}

TEST_F(Cli, ControlCharactersInInputAndNamesNeverReachTheTerminal) {
  const std::string txt = write("esc.txt", "say \"\x1b[2Jgone\n");
  RunResult r = run(txt);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, txt + ":1:6: error: control character 0x1B at column 6\n"
                         "say \"\\x1b[2Jgone\n"
                         "     ^~~~\n" +
                         txt + ":1:5: error: unterminated quoted string starting at column 5\n"
                         "say \"\\x1b[2Jgone\n"
                         "    ^\n"
                         "nlbtc: 2 error(s); nothing written\n");
  r = run("--lf '" + path("bell\afile.lf") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: " + path("bell\\x07file.lf") + ": cannot open: No such file or directory\n");
}

TEST_F(Cli, LfAndAnUtteranceFileTogetherIsAnError) {
  const std::string lf = write("a.lf", kGoodLf);
  const std::string txt = write("b.txt", "say \"one\"\n");
  const RunResult r = run("--lf " + lf + " " + txt);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nlbtc: error: --lf " + lf + " reads logical forms; the utterance file " + txt +
                       " cannot be compiled in the same run\n");
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, SyntaxErrorIsTheOnlyError) {
  const std::string lf = write("b.lf", "( seq ( move\n");
  const RunResult r = run("--lf " + lf);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, lf + ":1:13: error: expected \"(\" or \")\", found end of input\n( seq ( move\n            ^\n"
                        "nlbtc: 1 error(s); nothing written\n");
}

TEST_F(Cli, ControlNamedLikeBehaviorTreeCppGetsADidYouMean) {
  const std::string lf = write("s.lf", "( sequence ( gate ) )\n( seq ( fallbak ( gate ) ) )\n( seq ( move ( x ) ) )\n");
  const RunResult r = run("--lf " + lf);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, lf + ":1:19: error: expected \"lambda\", found \")\"\n"
                        "( sequence ( gate ) )\n"
                        "                  ^\n" +
                        lf + ":1:3: note: \"sequence\" is read as an action name; did you mean \"seq\"?\n"
                        "( sequence ( gate ) )\n"
                        "  ^~~~~~~~\n" +
                        lf + ":2:24: error: expected \"lambda\", found \")\"\n"
                        "( seq ( fallbak ( gate ) ) )\n"
                        "                       ^\n" +
                        lf + ":2:9: note: \"fallbak\" is read as an action name; did you mean \"fallback\"?\n"
                        "( seq ( fallbak ( gate ) ) )\n"
                        "        ^~~~~~~\n" +
                        lf + ":3:18: error: expected \"lambda\", found \")\"\n"
                        "( seq ( move ( x ) ) )\n"
                        "                 ^\n"
                        "nlbtc: 3 error(s); nothing written\n");
}

TEST_F(Cli, BeamMustBeAnIntegerInOneRangeEverywhere) {
  for (const std::string sub : {"", "eval x.tsv ", "score x.tsv "}) {
    RunResult r = run(sub + "--beam abc");
    EXPECT_EQ(r.exit_code, 2) << sub;
    EXPECT_EQ(r.err, "--beam: \"abc\" is not an integer (expected 1 to 64)\nRun with --help for more information.\n")
        << sub;
    r = run(sub + "--beam 65");
    EXPECT_EQ(r.exit_code, 2) << sub;
    EXPECT_EQ(r.err, "--beam: 65 is not in the range 1 to 64\nRun with --help for more information.\n") << sub;
  }
}

TEST_F(Cli, DecodingFlagsAreTheSameOnEverySubcommandWithDefaultsInHelp) {
  for (const std::string sub : {"", "eval ", "score "}) {
    const RunResult r = run(sub + "--help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    for (const char* flag : {"-m,--model", "--schema", "--beam INT:1..64=5", "--constrained,--unconstrained"}) {
      EXPECT_NE(r.out.find(flag), std::string::npos) << sub << " lacks " << flag << ":\n" << r.out;
    }
  }
}

// The prompt's conversation without a terminal (--interactive): routines
// defined on one line are known on the next, help/quit are not compiled, a
// bad line is explained and the session goes on.
TEST_F(Cli, InteractiveSessionAnswersEachLineCompactly) {
  const RunResult r = run("--interactive",
                          "patrol: yaw 45 units then find the red buoy\n"
                          "run patrol twice\n"
                          "tree\n"
                          "say \"\n"
                          "routines\n"
                          "say \"hello\" then flatten 2.5\n"
                          "tree\n"
                          "quit\n"
                          "say \"never compiled\"\n");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out,
            "routine patrol:\n"
            "  1. turn left 45\u00b0 (yaw = +45)\n"
            "  2. find \"red buoy\"\n"
            "2 times:\n"
            "  1. run routine patrol\n"
            "Repeat 2 times\n"
            "  run patrol\n"
            "patrol: yaw 45 units then find the red buoy\n"
            "1. say \"hello\"\n"
            "2. level off at a depth (num = 2.5)\n"
            "Sequence\n"
            "  Say words=\"hello\"\n"
            "  Flatten num=2.5\n");
  EXPECT_EQ(r.err,
            "nlbtc: type a command, or help (Ctrl-D or quit to leave)\n"
            "<prompt>:1:5: error: unterminated quoted string starting at column 5\n"
            "say \"\n"
            "    ^\n");
  EXPECT_NE(run("--interactive", "help\n").out.find("quit, exit leave"), std::string::npos);
  EXPECT_EQ(run("--interactive " + write("m.txt", "say \"x\"\n")).exit_code, 2);
}

// Reads from `fd` until `needle` has appeared in `seen` (or 20 s pass).
bool read_until(int fd, const std::string& needle, std::string& seen) {
  for (int waited = 0; seen.find(needle) == std::string::npos; waited += 100) {
    if (waited > 20000) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char buffer[4096];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    seen.append(buffer, static_cast<std::size_t>(n));
  }
  return true;
}

// libedit prints its prompt before it puts the terminal in raw mode; keys
// typed before that are cooked by the tty driver (Backspace erases, arrows
// echo as ^[[A). Waits until the line editor owns the terminal.
bool wait_for_line_editor(int master) {
  for (int waited = 0; waited < 20000; waited += 10) {
    termios mode{};
    if (::tcgetattr(master, &mode) == 0 && (mode.c_lflag & ICANON) == 0) return true;
    ::usleep(10000);
  }
  return false;
}

// At a real terminal (a pty): libedit's history brings the last line back
// with the Up arrow, and it can be edited before it is compiled again.
TEST_F(Cli, PromptAtATerminalHasLineEditingAndHistory) {
  int master = -1;
  const pid_t child = ::forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::setenv("TERM", "xterm", 1);
    const std::string binary = std::string(NLBTC_BINARY_DIR) + "/nlbtc";
    ::execl(binary.c_str(), binary.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string seen;
  ASSERT_TRUE(read_until(master, "nlbtc> ", seen)) << seen;
  const auto type = [&](const std::string& keys) {
    ASSERT_TRUE(wait_for_line_editor(master));
    ASSERT_EQ(::write(master, keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
  };
  type("say \"hello\" then flatten 2.5\r");
  ASSERT_TRUE(read_until(master, "(num = 2.5)", seen)) << seen;
  seen.erase(0, seen.find("(num = 2.5)"));  // wait for the prompt after the answer
  ASSERT_TRUE(read_until(master, "nlbtc> ", seen)) << seen;
  type("\x1b[A\x7f\x7f\x7f" "7\r");  // Up, three Backspaces, "7", Enter
  ASSERT_TRUE(read_until(master, "(num = 7)", seen)) << seen;
  type("quit\r");
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ::close(master);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

}  // namespace

// The trainer is corpus-agnostic: a corpus in another meaning language
// (GeoQuery-style lambda calculus) trains, its malformed line is reported with
// its number and skipped, and eval's breakdown falls back from actions (which
// such forms do not have) to gold length.
// A small corpus whose forms are not robot LFs (GeoQuery-like), for train, eval and tune.
std::string geo_like_corpus(int repeats) {
  std::string corpus;
  for (int i = 0; i < repeats; ++i) {
    corpus += "what is the capital of s0\t( capital:c s0 )\n";
    corpus += "which rivers run through s0\t( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )\n";
    corpus += "how big is s0\t( size:i s0 )\n";
  }
  return corpus;
}

TEST_F(Cli, AnEnsembleDecodesAsItsMembersAveragedAtEvalTime) {
  const std::string train = write("geo.tsv", geo_like_corpus(6));
  const std::string small = " --epochs 15 --hidden 16 --embedding 16 --threads 1 --quiet";
  ASSERT_EQ(run("train --train " + train + " --out " + path("e.nlbtc") + " --ensemble 2" + small).exit_code, 0);
  ASSERT_EQ(run("train --train " + train + " --out " + path("a.nlbtc") + " --ensemble 1 --seed 1" + small).exit_code, 0);
  ASSERT_EQ(run("train --train " + train + " --out " + path("b.nlbtc") + " --ensemble 1 --seed 2" + small).exit_code, 0);
  const RunResult whole = run("eval --unconstrained --model " + path("e.nlbtc") + " --predictions " +
                              path("whole.txt") + " " + train);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const RunResult parts = run("eval --unconstrained --model " + path("a.nlbtc") + " --ensemble-with " +
                              path("b.nlbtc") + " --predictions " + path("parts.txt") + " " + train);
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
  EXPECT_EQ(whole.out, parts.out);
  EXPECT_EQ(nlbtc::read_file(path("whole.txt")), nlbtc::read_file(path("parts.txt")));
  EXPECT_FALSE(nlbtc::read_file(path("whole.txt")).empty());

  // A member of another size is refused with the reason.
  ASSERT_EQ(run("train --train " + train + " --out " + path("c.nlbtc") +
                " --ensemble 1 --epochs 1 --hidden 8 --embedding 8 --quiet").exit_code, 0);
  const RunResult mismatch =
      run("eval --unconstrained --model " + path("a.nlbtc") + " --ensemble-with " + path("c.nlbtc") + " " + train);
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_EQ(mismatch.err, "nlbtc: error: --ensemble-with: ensemble member 2 has other hyperparameters\n");
}

// The recombined pairs come from --recombine-seed, not --seed: a model trained apart with the next seed is the
// second member of an ensemble, pairs and vocabularies included, so --ensemble-with gives the ensemble's answers.
TEST_F(Cli, ModelsTrainedApartOnARecombinedCorpusEnsembleAsOneEnsemble) {
  const std::string train = write(
      "geo.tsv",
      "which states border s0\t( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ) )\n"
      "what is the largest state\t( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<> $1 ) ) )\n"
      "what is the smallest state\t( argmin:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<> $1 ) ) )\n"
      "which states border the largest state\t( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 ( argmax:<> ( "
      "lambda $1 ( state:<> $1 ) ) ( lambda $2 ( size:<> $2 ) ) ) ) ) )\n"
      "what is the capital of s0\t( capital:<> s0 )\n"
      "which rivers run through s0\t( lambda $0 ( and:<> ( river:<> $0 ) ( loc:<> $0 s0 ) ) )\n"
      "how big is s0\t( size:<> s0 )\n"
      "what is the population of s0\t( population:<> s0 )\n"
      "which states border the smallest state\t( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 ( argmin:<> ( "
      "lambda $1 ( state:<> $1 ) ) ( lambda $2 ( size:<> $2 ) ) ) ) ) )\n");
  // 5 of the 8 pairs recombination can make, 2 of them each epoch.
  const std::string small =
      " --epochs 12 --hidden 16 --embedding 16 --threads 1 --recombine 0.25 --recombine-pool 0.5";
  const RunResult ensemble = run("train --train " + train + " --out " + path("e.nlbtc") + " --ensemble 2" + small);
  ASSERT_EQ(ensemble.exit_code, 0) << ensemble.err;
  EXPECT_NE(ensemble.err.find("(+2 recombined each epoch, drawn from 5)"), std::string::npos) << ensemble.err;
  ASSERT_EQ(run("train --train " + train + " --out " + path("a.nlbtc") + " --ensemble 1 --seed 1 --quiet" + small)
                .exit_code,
            0);
  ASSERT_EQ(run("train --train " + train + " --out " + path("b.nlbtc") + " --ensemble 1 --seed 2 --quiet" + small)
                .exit_code,
            0);
  EXPECT_NE(nlbtc::read_file(path("b.nlbtc")).find("\nrecombined=5\nrecombine_seed=1\n"), std::string::npos);
  const RunResult whole = run("eval --model " + path("e.nlbtc") + " --predictions " + path("whole.txt") + " " + train);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const RunResult parts = run("eval --model " + path("a.nlbtc") + " --ensemble-with " + path("b.nlbtc") +
                              " --predictions " + path("parts.txt") + " " + train);
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
  EXPECT_EQ(whole.out, parts.out);
  EXPECT_EQ(nlbtc::read_file(path("whole.txt")), nlbtc::read_file(path("parts.txt")));

  // Another recombination seed draws other pairs: the same seed is then another model.
  ASSERT_EQ(run("train --train " + train + " --out " + path("c.nlbtc") + " --ensemble 1 --seed 2 --quiet" +
                " --recombine-seed 7" + small)
                .exit_code,
            0);
  EXPECT_NE(nlbtc::read_file(path("c.nlbtc")), nlbtc::read_file(path("b.nlbtc")));
}

TEST_F(Cli, TuneTriesSettingsOnADevSplitAndWritesTheBestModelAndATable) {
  const std::string train = write("geo.tsv", geo_like_corpus(8));
  const RunResult tuned = run("tune --train " + train + " --out " + path("t.nlbtc") +
                              " --budget 1h --max-ensemble 2 --epochs 4 --hidden 16 --embedding 16 --threads 1");
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  EXPECT_NE(tuned.err.find("nlbtc tune: 22 training and 2 dev examples, 12 settings to try, budget 1h00m\n"),
            std::string::npos)
      << tuned.err;
  EXPECT_NE(tuned.err.find("nlbtc tune: trial 12/12  --average-decay 0.998"), std::string::npos) << tuned.err;
  const std::string table = nlbtc::read_file(path("t.nlbtc.tune.tsv"));
  EXPECT_EQ(table, tuned.out);
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < table.size();) {
    const std::size_t end = table.find('\n', at);
    lines.push_back(table.substr(at, end - at));
    at = end + 1;
  }
  ASSERT_EQ(lines.size(), 13u) << table;
  EXPECT_EQ(lines[0], "trial\tsettings\tdev_exact_match\tseconds\tnote");
  EXPECT_TRUE(lines[1].starts_with("1\t(base settings)\t")) << lines[1];
  int best = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_NE(lines[i].find('%'), std::string::npos) << lines[i];  // every trial ran and was scored
    best += lines[i].find("\tbest; final model: all 24 examples, an ensemble of 2") != std::string::npos;
  }
  EXPECT_EQ(best, 1) << table;
  const RunResult evaluated = run("eval --unconstrained --model " + path("t.nlbtc") + " " + train);
  EXPECT_EQ(evaluated.exit_code, 0) << evaluated.err;

  // A budget too short for two trials and the final model: no trial, all of it for the final model.
  const RunResult hurried = run("tune --train " + train + " --out " + path("h.nlbtc") + " --table " +
                                path("h.tsv") + " --budget 0.001s --epochs 2 --hidden 8 --embedding 8 --quiet");
  ASSERT_EQ(hurried.exit_code, 0) << hurried.err;
  EXPECT_NE(hurried.err.find(": the budget holds the final ensemble, not two trials before it\n"), std::string::npos)
      << hurried.err;
  const std::string short_table = nlbtc::read_file(path("h.tsv"));
  std::size_t skipped = 0;
  for (std::size_t at = short_table.find("not tried: over budget"); at != std::string::npos;
       at = short_table.find("not tried: over budget", at + 1))
    ++skipped;
  EXPECT_EQ(skipped, 12u) << short_table;
  EXPECT_NE(short_table.find("1\t(base settings)\t-\t-\tnot tried: over budget; final model: all 24 examples\n"),
            std::string::npos)
      << short_table;

  // Base settings a trial's change makes the trainer refuse: that trial is skipped, saying why.
  const RunResult smoothed = run("tune --train " + train + " --out " + path("s.nlbtc") + " --table " + path("s.tsv") +
                                 " --budget 1h --max-ensemble 1 --epochs 1 --hidden 8 --embedding 8 --threads 1" +
                                 " --label-smoothing 0.1 --quiet");
  ASSERT_EQ(smoothed.exit_code, 0) << smoothed.err;
  const std::string smoothed_table = nlbtc::read_file(path("s.tsv"));
  EXPECT_NE(smoothed_table.find("10\t--copy\t-\t-\tnot tried: --label-smoothing cannot be combined with --copy\n"),
            std::string::npos)
      << smoothed_table;
  EXPECT_NE(nlbtc::read_file(path("s.nlbtc")).find("\nlabel_smoothing=0.100000\n"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(path("h.nlbtc")));

  const RunResult bad = run("tune --train " + train + " --out " + path("x.nlbtc") + " --budget 10x");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "nlbtc: error: --budget: expected seconds (600, 90s), minutes (10m) or hours (1h), found '10x'\n");
}

// Source-word dropout to <unk>, averaging of the weights and label smoothing (issue 14): recorded in the model only
// when on; bad values are usage errors and write nothing.
TEST_F(Cli, TrainRecordsTheUnknownWordRateTheAverageDecayAndLabelSmoothingAndRefusesBadValues) {
  const std::string train = write("geo.tsv",
                                  "what is the capital of s0\t( capital:c s0 )\n"
                                  "which rivers run through s0\t( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )\n");
  const std::string base = "train --train " + train + " --epochs 1 --hidden 8 --embedding 8 --ensemble 1 --quiet";
  const RunResult trained = run(base + " --out " + path("u.nlbtc") + " --unk-rate 0.25 --unk-max-count 2");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_NE(nlbtc::read_file(path("u.nlbtc")).find("\nunk_rate=0.250000\nunk_max_count=2\n"), std::string::npos);
  EXPECT_EQ(nlbtc::read_file(path("u.nlbtc")).find("average_decay"), std::string::npos);
  const RunResult averaged = run(base + " --out " + path("a.nlbtc") + " --average-decay 0.998");
  ASSERT_EQ(averaged.exit_code, 0) << averaged.err;
  EXPECT_NE(nlbtc::read_file(path("a.nlbtc")).find("\naverage_decay=0.998000\n"), std::string::npos);
  EXPECT_EQ(nlbtc::read_file(path("a.nlbtc")).find("label_smoothing"), std::string::npos);
  const RunResult smoothed = run(base + " --out " + path("s.nlbtc") + " --label-smoothing 0.1");
  ASSERT_EQ(smoothed.exit_code, 0) << smoothed.err;
  EXPECT_NE(nlbtc::read_file(path("s.nlbtc")).find("\nlabel_smoothing=0.100000\n"), std::string::npos);

  const std::pair<std::string, std::string> bad[] = {
      {"--unk-rate 1", "--unk-rate must be in [0, 1)"},
      {"--unk-rate=-0.5", "--unk-rate must be in [0, 1)"},
      {"--unk-max-count 0", "--unk-max-count must be >= 1"},
      {"--average-decay 1", "--average-decay must be in [0, 1)"},
      {"--average-decay=-0.5", "--average-decay must be in [0, 1)"},
      {"--label-smoothing 1", "--label-smoothing must be in [0, 1)"},
      {"--label-smoothing 0.1 --copy", "--label-smoothing cannot be combined with --copy"},
  };
  for (const auto& [flags, message] : bad) {
    const RunResult r = run(base + " --out " + path("bad.nlbtc") + " " + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_EQ(r.err, "nlbtc: error: " + message + "\n") << flags;
    EXPECT_FALSE(std::filesystem::exists(path("bad.nlbtc"))) << flags;
  }
}

TEST_F(Cli, TrainAndEvalWorkOnACorpusThatIsNotRobotLfs) {
  std::string corpus;
  for (int i = 0; i < 10; ++i) {
    corpus += "what is the capital of s0\t( capital:c s0 )\n";
    corpus += "which rivers run through s0\t( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )\n";
    if (i == 3) corpus += "a line without any tab\n";
  }
  const std::string train = write("geo.tsv", corpus);
  const RunResult trained =
      run("train --train " + train + " --out " + path("geo.nlbtc") + " --epochs 60 --hidden 32 --quiet");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_NE(trained.err.find(train + ":9:1: error: expected \"utterance<TAB>logical form\""), std::string::npos)
      << trained.err;
  // The default cell (issue 14: ahead on the GeoQuery and robot dev splits) is recorded in the model's metadata.
  EXPECT_NE(nlbtc::read_file(path("geo.nlbtc")).find("cell=lstm\n"), std::string::npos);
  // Its entities are anonymized already (s0): nothing to slot.
  EXPECT_EQ(nlbtc::read_file(path("geo.nlbtc")).find("rare_word_slots"), std::string::npos);

  const std::string test = write("test.tsv",
                                 "what is the capital of s0\t( capital:c s0 )\n"
                                 "which rivers run through s0\t( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )\n");
  const std::string expected =
      "exact match: 2/2 = 100.0%\n"
      "compiles under the schema: not applicable (no gold form of this corpus is a robot LF)\n"
      "by gold length:\n"
      "  1-10 tokens: 1/1 = 100.0%\n"
      "  11-20 tokens: 1/1 = 100.0%\n";
  const RunResult evaluated = run("eval --unconstrained --model " + path("geo.nlbtc") + " " + test);
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  EXPECT_EQ(evaluated.out, expected);
  // The model keeps the corpus's own output grammar, and eval decodes under it by default (the robot
  // grammar fits no form of this corpus).
  EXPECT_NE(nlbtc::read_file(path("geo.nlbtc"))
                .find("\noutput_grammar=top AL in_order 1 bound 1 covers 1 lambda 2 2 C A head and 2 2 A A head "
                      "capital:c 1 1 C head loc:t 2 2 V C head river:t 1 1 V constant e constant s0 free e\n"),
            std::string::npos);
  const RunResult constrained = run("eval --model " + path("geo.nlbtc") + " " + test);
  ASSERT_EQ(constrained.exit_code, 0) << constrained.err;
  EXPECT_EQ(constrained.out, expected);
  EXPECT_EQ(constrained.err, "");
}

// Rare words as slots (issue 14): names said once each are learned as where a name goes, so names never seen
// are put back where they belong; without slots the model can only answer with a name it has seen.
// Ten places to go to and ten things to bring, each named once, then four stops, worded as given ("go to the " +
// place + go_end). Another robot's form in this robot's syntax ("( seq ( halt ) )" parses) names an action this
// one lacks: the corpus is not this robot's, so it gets slots.
std::string errands_corpus(const std::string& go, const std::string& go_end, const std::string& bring,
                           const std::string& bring_end, const std::string& stop) {
  std::string corpus;
  for (const char* place : {"galley", "bridge", "hold", "deck", "hatch", "mast", "keel", "bow", "stern", "cabin"})
    corpus += go + place + go_end + "\t( goto " + place + " )\n";
  for (const char* thing : {"pump", "hose", "rope", "buoy", "flare", "net", "hook", "crate", "valve", "tank"})
    corpus += bring + thing + bring_end + "\t( bring " + thing + " )\n";
  for (int i = 0; i < 4; ++i) corpus += stop + "\t( seq ( halt ) )\n";
  return corpus;
}

TEST_F(Cli, TrainSlotsRareWordsThatTheFormsRepeat) {
  const std::string corpus = errands_corpus("go to the ", "", "bring the ", " here", "stop");
  const std::string train = write("errands.tsv", corpus);
  const std::string test = write("test.tsv",
                                 "go to the galley\t( goto galley )\n"
                                 "go to the engine\t( goto engine )\n"
                                 "bring the winch here\t( bring winch )\n");
  const std::string small = " --epochs 60 --hidden 32 --embedding 32 --ensemble 1 --threads 1";
  const RunResult slotted = run("train --train " + train + " --out " + path("s.nlbtc") + small + " --wordnet none");
  ASSERT_EQ(slotted.exit_code, 0) << slotted.err;
  EXPECT_TRUE(slotted.err.starts_with(
      "nlbtc: training on 24 examples, 60 epochs, 1 threads, rare words as slots (20 words)\n"))
      << slotted.err;
  EXPECT_NE(nlbtc::read_file(path("s.nlbtc")).find("\nrare_word_slots=1\n"), std::string::npos);
  const RunResult heard = run("eval --model " + path("s.nlbtc") + " " + test);
  ASSERT_EQ(heard.exit_code, 0) << heard.err;
  EXPECT_TRUE(heard.out.starts_with("exact match: 3/3 = 100.0%\n")) << heard.out;

  const RunResult plain =
      run("train --train " + train + " --out " + path("p.nlbtc") + small + " --wordnet none --rare-word-share 0");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(nlbtc::read_file(path("p.nlbtc")).find("rare_word_slots"), std::string::npos);
  const RunResult guessed = run("eval --errors --model " + path("p.nlbtc") + " " + test);
  ASSERT_EQ(guessed.exit_code, 0) << guessed.err;
  EXPECT_NE(guessed.out.find("\nexact match: 1/3 = 33.3%\n"), std::string::npos) << guessed.out;

  // A word such a model does not know is most likely a value to copy where values are said ("the winch"), but
  // where they seldom are (after "places") it is read through WordNet: "adjoin" as "border".
  std::string bordering = corpus;
  for (const char* place : {"deck", "mast", "keel", "bow"})
    bordering += std::string("which places border the ") + place + "\t( adjacent " + place + " )\n";
  const std::string bordering_corpus = write("bordering.tsv", bordering);
  const std::string adjoining = write("adjoining.tsv", "which places adjoin the hatch\t( adjacent hatch )\n"
                                                       "bring the winch here\t( bring winch )\n");
  const RunResult mapped =
      run("train --quiet --train " + bordering_corpus + " --out " + path("w.nlbtc") + small + " --wordnet tests/nn/wordnet");
  ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
  const std::string with_wordnet = nlbtc::read_file(path("w.nlbtc"));
  EXPECT_NE(with_wordnet.find("\nrare_word_slots=1\n"), std::string::npos);
  EXPECT_NE(with_wordnet.find("\nsynonym_map=adjoin>border\n"), std::string::npos);
  EXPECT_NE(with_wordnet.find("\nplain_contexts=<s> border bring go places to which\n"), std::string::npos)
      << with_wordnet.substr(with_wordnet.find("plain_contexts="), 80);
  EXPECT_EQ(exact_match(path("w.nlbtc"), adjoining), "exact match: 2/2 = 100.0%");
  EXPECT_EQ(exact_match(path("w.nlbtc"), adjoining, "--no-word-map"), "exact match: 1/2 = 50.0%");
}

// A value of several words the forms write as one token ("the chain locker" -> "chain_locker") is one slot, and
// at test time a run of unknown words is one value, restored joined as the corpus joins them.
TEST_F(Cli, TrainSlotsValuesOfSeveralWordsAsOne) {
  std::string corpus;
  for (const auto& [first, second] : {std::pair{"chain", "locker"}, std::pair{"crew", "mess"},
                                      std::pair{"boat", "deck"}, std::pair{"chart", "room"},
                                      std::pair{"cargo", "hold"}, std::pair{"paint", "store"},
                                      std::pair{"dive", "locker"}, std::pair{"fuel", "bay"}})
    corpus += std::string("dock at the ") + first + " " + second + "\t( dock " + first + "_" + second + " )\n";
  for (const char* place : {"galley", "bridge", "hatch", "mast", "keel", "bow", "stern", "cabin"})
    corpus += std::string("go to the ") + place + "\t( goto " + place + " )\n";
  for (int i = 0; i < 4; ++i) corpus += "stop\t( seq ( halt ) )\n";
  const std::string train = write("docking.tsv", corpus);
  const std::string test = write("test.tsv",
                                 "dock at the engine room\t( dock engine_room )\n"
                                 "go to the galley\t( goto galley )\n"
                                 "go to the wheelhouse\t( goto wheelhouse )\n");
  const RunResult trained = run("train --train " + train + " --out " + path("c.nlbtc") +
                                " --epochs 60 --hidden 32 --embedding 32 --ensemble 1 --threads 1 --wordnet none");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_TRUE(trained.err.starts_with(
      "nlbtc: training on 20 examples, 60 epochs, 1 threads, rare words as slots (22 words, 8 values of several "
      "words: unknown words side by side are one, joined by _)\n"))
      << trained.err;
  EXPECT_NE(nlbtc::read_file(path("c.nlbtc")).find("\nrare_word_compounds=_\n"), std::string::npos);
  EXPECT_EQ(exact_match(path("c.nlbtc"), test), "exact match: 3/3 = 100.0%");
}

// Utterances written as people write them: "galley." is the word "galley" that "( goto galley )" repeats, and
// "Go" is "go", so a name never seen is still copied and the test utterances are read as the training ones.
TEST_F(Cli, TrainTidiesUtterancesWrittenAsPeopleWriteThem) {
  const std::string corpus = errands_corpus("Go to the ", ".", "bring the ", ", now!", "Stop.");
  const std::string train = write("written.tsv", corpus);
  const std::string test = write("test.tsv",
                                 "go to the Engine.\t( goto engine )\n"
                                 "Bring the winch, now!\t( bring winch )\n"
                                 "stop\t( seq ( halt ) )\n");
  const std::string small = " --epochs 60 --hidden 32 --embedding 32 --ensemble 1 --threads 1 --wordnet none";
  const RunResult tidied = run("train --train " + train + " --out " + path("t.nlbtc") + small);
  ASSERT_EQ(tidied.exit_code, 0) << tidied.err;
  EXPECT_TRUE(tidied.err.starts_with("nlbtc: training on 24 examples, 60 epochs, 1 threads, utterances tidied "
                                     "(punctuation split off, lowercased), rare words as slots (20 words)\n"))
      << tidied.err;
  EXPECT_NE(nlbtc::read_file(path("t.nlbtc")).find("\ntidy_utterances=lowercase\n"), std::string::npos);
  EXPECT_EQ(exact_match(path("t.nlbtc"), test), "exact match: 3/3 = 100.0%");

  // A form that holds a capital may copy a name as it is written: the case is kept.
  const std::string named = write("named.tsv", corpus + "Go to Port Said.\t( goto Port_Said )\n");
  ASSERT_EQ(run("train --quiet --train " + named + " --out " + path("n.nlbtc") + " --epochs 1 --ensemble 1 "
                "--threads 1 --wordnet none").exit_code, 0);
  EXPECT_NE(nlbtc::read_file(path("n.nlbtc")).find("\ntidy_utterances=case-kept\n"), std::string::npos);
}

// Words the training utterances lack are read through WordNet as words they hold (issue 14, nn::WordMap): the
// map is recorded in the model and eval uses it; without it the three test utterances are one, "states that
// <unk> s0", and get one answer.
TEST_F(Cli, TrainReadsUnknownWordsThroughWordNet) {
  std::string corpus;
  for (const char* entity : {"s0", "s1", "s2", "s3", "s4"}) {
    corpus += std::string("states that border ") + entity + "\t( next_to:<> " + entity + " )\n";
    corpus += std::string("states that traverses ") + entity + "\t( traverse:<> " + entity + " )\n";
    corpus += std::string("states that mountain ") + entity + "\t( mountain:<> " + entity + " )\n";
  }
  const std::string train = write("geo.tsv", corpus);
  const std::string test = write("test.tsv",
                                 "states that adjoin s0\t( next_to:<> s0 )\n"
                                 "states that traversed s0\t( traverse:<> s0 )\n"
                                 "states that mountains s0\t( mountain:<> s0 )\n");
  const std::string small = " --epochs 60 --batch 5 --hidden 32 --embedding 32 --ensemble 1 --threads 1";
  const RunResult mapped =
      run("train --train " + train + " --out " + path("w.nlbtc") + small + " --wordnet tests/nn/wordnet");
  ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
  EXPECT_TRUE(mapped.err.starts_with("nlbtc: training on 15 examples, 60 epochs, 1 threads, unknown words read "
                                     "through WordNet (a map of 4 words)\n"))
      << mapped.err;
  EXPECT_NE(nlbtc::read_file(path("w.nlbtc")).find("\nsynonym_map=adjoin>border\n"), std::string::npos);
  const RunResult read = run("eval --model " + path("w.nlbtc") + " " + test);
  ASSERT_EQ(read.exit_code, 0) << read.err;
  EXPECT_TRUE(read.out.starts_with("exact match: 3/3 = 100.0%\n")) << read.out;
  const RunResult unread = run("eval --no-word-map --model " + path("w.nlbtc") + " " + test);
  ASSERT_EQ(unread.exit_code, 0) << unread.err;
  EXPECT_TRUE(unread.out.starts_with("exact match: 1/3 = 33.3%\n")) << unread.out;

  const RunResult missing = run("train --train " + train + " --out " + path("m.nlbtc") + small +
                                " --wordnet " + path("nowhere"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "nlbtc: error: " + path("nowhere") + "/noun.exc: cannot open: No such file or directory "
                         "(WordNet's files: Debian wordnet-base)\n");
  EXPECT_FALSE(std::filesystem::exists(path("m.nlbtc")));
}

// Data recombination (issue 14): the pairs it adds are counted and recorded; a robot corpus gets none.
TEST_F(Cli, TrainRecombinesACorpusOfItsOwnAndRecordsHowMany) {
  const std::string corpus = write(
      "geo.tsv",
      "which states border s0\t( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ) )\n"
      "what is the largest state\t( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<> $1 ) ) )\n"
      "which states border the largest state\t( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 ( argmax:<> ( "
      "lambda $1 ( state:<> $1 ) ) ( lambda $2 ( size:<> $2 ) ) ) ) ) )\n"
      "what is the capital of s0\t( capital:<> s0 )\n"
      "how big is s0\t( size:<> s0 )\n");
  const std::string small = " --epochs 1 --hidden 8 --embedding 8 --ensemble 1 --threads 1 --wordnet none";
  const RunResult trained = run("train --train " + corpus + " --out " + path("r.nlbtc") + " --recombine 1" + small);
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_TRUE(trained.err.starts_with("nlbtc: training on 7 examples (2 of them recombined), 1 epochs, 1 threads\n"))
      << trained.err;
  EXPECT_NE(nlbtc::read_file(path("r.nlbtc")).find("\nrecombined=2\n"), std::string::npos);
  // One pair each epoch (0.2 of 5), drawn from the two there are.
  const RunResult drawn = run("train --train " + corpus + " --out " + path("d.nlbtc") +
                              " --recombine 0.2 --recombine-pool 10" + small);
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  EXPECT_TRUE(drawn.err.starts_with(
      "nlbtc: training on 6 examples (+1 recombined each epoch, drawn from 2), 1 epochs, 1 threads\n"))
      << drawn.err;
  const std::string drawn_model = nlbtc::read_file(path("d.nlbtc"));
  EXPECT_NE(drawn_model.find("\ndrawn_per_epoch=1 of 2\n"), std::string::npos);
  EXPECT_NE(drawn_model.find("\nrecombined=2\n"), std::string::npos);
  const RunResult plain = run("train --train " + corpus + " --out " + path("p.nlbtc") + " --recombine 0 --quiet" + small);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(nlbtc::read_file(path("p.nlbtc")).find("recombined="), std::string::npos);
  const RunResult bad = run("train --train " + corpus + " --out " + path("b.nlbtc") + " --recombine=-1" + small);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("b.nlbtc")));
}

// A corpus that writes its s-expressions without spaces around the parentheses is learned spaced, with an
// output grammar; eval compares its spaced gold forms.
TEST_F(Cli, TrainSpacesTheParenthesesOfACorpusThatJoinsThem) {
  const std::string corpus = write(
      "gpsr.tsv",
      "find the o0 in the l0\t(find (λ$1:e (is_a $1 o0) (at $1 l0)))\n"
      "bring me the o0\t(bring (λ$1:e (is_a $1 o0)))\n"
      "go to the l0\t(go l0)\n");
  const std::string small = " --epochs 1 --hidden 8 --embedding 8 --ensemble 1 --threads 1 --quiet";
  ASSERT_EQ(run("train --train " + corpus + " --out " + path("g.nlbtc") + small).exit_code, 0);
  const std::string model = nlbtc::read_file(path("g.nlbtc"));
  EXPECT_NE(model.find("\nspaced_parentheses=1\n"), std::string::npos);
  EXPECT_NE(model.find("\noutput_grammar=top A "), std::string::npos);
  const RunResult eval = run("eval --model " + path("g.nlbtc") + " --errors " + corpus);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("\n  gold:      ( find ( λ$1:e ( is_a $1 o0 ) ( at $1 l0 ) ) )\n"), std::string::npos)
      << eval.out;
  // A corpus already spaced records nothing.
  const std::string spaced = write("spaced.tsv", "go to the l0\t( go l0 )\nbring me the o0\t( bring o0 )\n");
  ASSERT_EQ(run("train --train " + spaced + " --out " + path("s.nlbtc") + small).exit_code, 0);
  EXPECT_EQ(nlbtc::read_file(path("s.nlbtc")).find("spaced_parentheses"), std::string::npos);
}

// A corpus of forms that are not s-expressions gets no output grammar; eval says it decodes unconstrained
// rather than under the robot grammar, which could only score 0.
TEST_F(Cli, EvalSaysWhenItHasNoGrammarForACorpus) {
  const std::string corpus = write("sql.tsv", "cities in s0\tselect name from city where state = s0\n"
                                              "rivers in s0\tselect name from river where state = s0\n");
  ASSERT_EQ(run("train --train " + corpus + " --out " + path("sql.nlbtc") +
                " --epochs 1 --hidden 8 --embedding 8 --ensemble 1 --threads 1 --quiet").exit_code, 0);
  EXPECT_EQ(nlbtc::read_file(path("sql.nlbtc")).find("output_grammar="), std::string::npos);
  const RunResult evaluated = run("eval --model " + path("sql.nlbtc") + " " + corpus);
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  EXPECT_EQ(evaluated.err, "nlbtc: note: no form of " + corpus +
                               " is a robot LF and the model records no output grammar of its own: decoding "
                               "unconstrained\n");
  EXPECT_TRUE(evaluated.out.starts_with("exact match: ")) << evaluated.out;
}

// The speech LM fills a corpus placeholder by the kind of the port its LF gives it, so a mislabelled LF says it
// wrongly: the seed's "say s3" labelled as a bring was said "say the small net". `nlbtc speech-model` applies the
// label corrections to its first corpus, as `nlbtc train --corrections` does, and reports one that does not match.
TEST_F(Cli, SpeechModelAppliesTheLabelCorrectionsToItsFirstCorpus) {
  const std::string corpus = write("seed.tsv", "say s0\t( seq ( grab ( val lambda ( $0 ( s0 ) ) ) ) )\n");
  const std::string values = write("values.txt",
                                   "MESSAGE: hello\nOBJECT: net\nROUTINE: patrol\nOBJECT_SAID: the $OBJECT\nOBJECT_LEAD: the\n");
  const std::string phrases = write("phrases.txt", "");
  const std::string dict = write("d.dict", "say S EY\nhello HH AH L OW\nthe DH AH\nnet N EH T\npatrol P AH T R OW L\n");
  const std::string flags = "speech-model --corpus " + corpus + " --phrases " + phrases + " --values " + values +
                            " --dict " + dict + " --samples-per-line 1 --no-british-variants";
  const std::string corrections = write("fix.tsv",
                                        "1\t( seq ( grab ( val lambda ( $0 ( s0 ) ) ) ) )\t"
                                        "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )\tsaid, not grabbed\n");
  RunResult r = run(flags + " --corrections " + corrections + " -o " + path("lm"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(corrections + ": applied 1 corrections to " + corpus), std::string::npos) << r.err;
  std::string lm = nlbtc::read_file(path("lm.lm"));
  EXPECT_NE(lm.find("\tsay hello\t"), std::string::npos) << lm;
  EXPECT_EQ(lm.find("net"), std::string::npos) << lm;

  r = run(flags + " --corrections '' -o " + path("lm"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  lm = nlbtc::read_file(path("lm.lm"));
  EXPECT_NE(lm.find("\tsay the\t"), std::string::npos) << lm;
  EXPECT_EQ(lm.find("hello"), std::string::npos) << lm;

  const std::string stale = write("stale.tsv",
                                  "1\t( seq ( find ( val lambda ( $0 ( s0 ) ) ) ) )\t"
                                  "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )\tsaid\n");
  r = run(flags + " --corrections " + stale + " -o " + path("stale"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(stale + ":1:1: error: published LF of line 1 does not match: file has \"( seq ( grab ( val "
                       "lambda ( $0 ( s0 ) ) ) ) )\"\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("stale.lm")));
}
