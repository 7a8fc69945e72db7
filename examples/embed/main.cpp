// Embedding nlbtc: load the model and the action schema once, then compile a
// hand-written logical form and a typed command to BehaviorTree.CPP XML.
// The default model and schema are found as the nlbtc CLI finds them
// (NLBTC_DATA_DIR, then share/nlbtc beside the program; README "Data files").
#include <iostream>

#include "nlbtc/compiler.hpp"

namespace {

// Prints the XML, or every diagnostic; returns whether it compiled.
bool show(const char* what, const nlbtc::CompileResult& result) {
  std::cout << "== " << what << "\n";
  if (!result.ok()) {
    std::cerr << result.rendered_diagnostics();
    return false;
  }
  std::cout << result.xml;
  return true;
}

}  // namespace

int main() {
  try {
    const nlbtc::Compiler compiler = nlbtc::Compiler::load();  // beam 5, constrained, BT.CPP v4
    bool ok = show("LF", compiler.compile_lf("( seq ( say ( words lambda ( $0 ( \"hello\" ) ) ) ) )", "hello.lf"));
    ok = show("command", compiler.compile_text("roll 30 degrees then find the orange buoy", "typed")) && ok;
    return ok ? 0 : 1;
  } catch (const nlbtc::CompilerError& e) {
    std::cerr << "embed: " << e.what() << "\n";
    return 2;
  }
}
