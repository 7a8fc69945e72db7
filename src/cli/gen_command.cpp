#include "gen_command.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "nlbtc/dataset.hpp"
#include "nlbtc/eval.hpp"
#include "nlbtc/gen.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/source.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc::cli {
namespace {

constexpr int kOk = 0;
constexpr int kInputErrors = 1;
constexpr int kFailure = 2;

}  // namespace

void add_gen_command(CLI::App& app, GenCommand& command) {
  CLI::App* gen = app.add_subcommand(
      "gen", "Generate training pairs for fallback/repeat/retry/routine calls from seed pairs and phrase templates");
  gen->add_option("--seed-data", command.seed_data, "seed pairs (utterance<TAB>LF); never the test set")
      ->required();
  gen->add_option("--corrections", command.corrections, "label corrections applied to the seed pairs");
  gen->add_option("--templates", command.templates, "phrase templates (data/templates/constructs.txt)")->required();
  gen->add_option("--out-train", command.out_train, "output: pairs with training phrasings")->required();
  gen->add_option("--out-heldout", command.out_heldout, "output: pairs with held-out phrasings and combinations")
      ->required();
  gen->add_option("--count", command.count, "number of training pairs")->capture_default_str();
  gen->add_option("--heldout-count", command.heldout_count, "number of held-out pairs")->capture_default_str();
  gen->add_option("--seed", command.seed, "random seed")->capture_default_str();
  gen->add_option("--heldout-combinations", command.heldout_combination_percent,
                  "percent of action combinations reserved for the held-out file")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  gen->add_flag("--normalize", command.normalize,
                "write utterances as the text stage normalises them (what the model reads at run time)");
}

int run_gen(const GenCommand& command) {
  if (command.seed_data.find("test_data") != std::string::npos) {
    std::cerr << "nlbtc gen: error: refusing to generate from " << command.seed_data
              << ": the seed test set is never used for training data\n";
    return kInputErrors;
  }
  try {
    const SourceFile seed_file(command.seed_data, read_file(command.seed_data));
    std::optional<SourceFile> corrections_file;
    if (!command.corrections.empty()) corrections_file.emplace(command.corrections, read_file(command.corrections));
    DiagnosticList diagnostics;
    int applied = 0;
    Corpus seed = eval::read_corrected_corpus(seed_file, corrections_file ? &*corrections_file : nullptr, diagnostics,
                                              &applied);
    if (corrections_file) {
      std::cerr << "nlbtc gen: applied " << applied << " corrections from " << command.corrections << "\n";
    }

    const SourceFile templates_file(command.templates, read_file(command.templates));
    DiagnosticList template_diagnostics(templates_file);
    const std::optional<gen::TemplateSet> templates = gen::parse_templates(templates_file, template_diagnostics);
    diagnostics.append(template_diagnostics);
    std::cerr << render_all(diagnostics);
    if (diagnostics.has_errors() || !templates) return kInputErrors;

    gen::AlignmentReport alignment;
    const std::vector<gen::SeedClause> clauses = gen::extract_clauses(seed, *templates, alignment);
    std::cerr << "nlbtc gen: " << alignment.examples << " seed pairs, " << alignment.aligned_examples
              << " aligned (" << alignment.lf_unusable << " LFs unusable, " << alignment.clause_count_mismatch
              << " clause/step count mismatches, " << alignment.placeholder_mismatch
              << " placeholder mismatches); " << alignment.clauses << " distinct clauses ("
              << alignment.clauses_not_bare << " clauses not starting with a listed verb, "
              << alignment.conflicting_clauses << " clause texts with conflicting labels dropped)\n";

    gen::GenOptions options;
    if (command.normalize) {
      options.normalize_utterance = [](const std::string& utterance) {
        return text::normalize_anonymized(utterance);
      };
    }
    std::vector<std::string> seed_utterances;
    seed_utterances.reserve(seed.examples.size());
    for (const Example& example : seed.examples) {
      seed_utterances.push_back(command.normalize ? options.normalize_utterance(example.utterance) : example.utterance);
    }

    options.train_count = command.count;
    options.heldout_count = command.heldout_count;
    options.seed = command.seed;
    options.heldout_combination_percent = command.heldout_combination_percent;
    const gen::Generated generated = gen::generate(*templates, clauses, seed_utterances, options);

    write_file_atomically(command.out_train, gen::to_tsv(generated.train));
    write_file_atomically(command.out_heldout, gen::to_tsv(generated.heldout));
    std::cerr << "nlbtc gen: wrote " << generated.train.size() << " pairs to " << command.out_train << " and "
              << generated.heldout.size() << " pairs to " << command.out_heldout << " (" << generated.attempts
              << " attempts)\n";
    if (generated.train.size() < command.count || generated.heldout.size() < command.heldout_count) {
      std::cerr << "nlbtc gen: error: could not compose as many distinct pairs as asked; add clauses or "
                   "templates, or ask for fewer\n";
      return kFailure;
    }
    return kOk;
  } catch (const IoError& error) {
    std::cerr << "nlbtc gen: error: " << printable(error.what()) << "\n";
    return kFailure;
  }
}

}  // namespace nlbtc::cli
