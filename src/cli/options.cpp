// Flags shared by several subcommands, so each is spelled, bounded and
// defaulted once.
#include <CLI/CLI.hpp>
#include <charconv>
#include <iostream>

#include "commands.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::cli {
namespace {

// CLI11's Range reports "abc" as out of range; a person needs to hear that it
// is not a number at all.
CLI::Validator integer_in(int min, int max) {
  const std::string bounds = std::to_string(min) + " to " + std::to_string(max);
  return CLI::Validator(
      [min, max, bounds](std::string& text) -> std::string {
        long long value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (error == std::errc::result_out_of_range) return text + " is not in the range " + bounds;
        if (error != std::errc() || stop != end) return "\"" + text + "\" is not an integer (expected " + bounds + ")";
        if (value < min || value > max) return text + " is not in the range " + bounds;
        return {};
      },
      std::to_string(min) + ".." + std::to_string(max));
}

}  // namespace

void add_decoding_options(CLI::App& app, DecodingFlags& flags) {
  app.add_option("-m,--model", flags.model, "neural model file (default: the shipped model/robot.nlbtc)");
  add_schema_option(app, flags.schema);
  app.add_option("--beam", flags.beam, "beam width for decoding (1: greedy)")
      ->capture_default_str()
      ->check(integer_in(CompilerOptions::kMinBeam, CompilerOptions::kMaxBeam));
  app.add_flag("--constrained,!--unconstrained", flags.constrained,
               "decode under the LF grammar and schema constraint (default), or without it (for comparison)");
}

void add_schema_option(CLI::App& app, std::string& schema) {
  app.add_option("--schema", schema,
                 "action schema, a BehaviorTree.CPP TreeNodesModel (default: the shipped data/schema/robot.xml)");
}

CompilerOptions compiler_options(const DecodingFlags& flags) {
  CompilerOptions options;
  options.model_path = flags.model;
  options.schema_path = flags.schema;
  options.beam = flags.beam;
  options.constrained = flags.constrained;
  return options;
}

std::optional<Compiler> load_compiler(const CompilerOptions& options) {
  try {
    return Compiler::load(options);
  } catch (const CompilerError& e) {
    std::cerr << render_all(e.diagnostics());
    report_error(e.what());
    return std::nullopt;
  }
}

std::optional<std::string> read_input(const std::string& path) {
  try {
    return read_file(path);
  } catch (const IoError& e) {
    report_error(e.what());
    return std::nullopt;
  }
}

void report_error(std::string_view message) {
  // A message may span lines (a list of places looked); each line is made printable.
  std::string out = "nlbtc: error: ";
  for (std::size_t at = 0;;) {
    const std::size_t end = message.find('\n', at);
    out += printable(message.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at));
    if (end == std::string_view::npos) break;
    out += '\n';
    at = end + 1;
  }
  std::cerr << out << "\n";
}

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

}  // namespace nlbtc::cli
