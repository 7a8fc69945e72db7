// The main job's throughput: a 10,000-line file of typed commands through the
// shipped model (text stage, constrained beam-5 decoding, parse, bind, validate)
// to XML, single thread.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "nlbtc/codegen.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"

namespace {

const std::string kRoot = NLBTC_SOURCE_DIR;

struct Fixture {
  nlbtc::nn::Model model = nlbtc::nn::Model::load(kRoot + "/model/robot.nlbtc");
  nlbtc::Schema schema;
  std::string commands;  // 10,000 lines, the typed eval commands over and over
  Fixture() {
    nlbtc::DiagnosticList diagnostics;
    nlbtc::SourceFile schema_source("robot.xml", nlbtc::read_file(kRoot + "/data/schema/robot.xml"));
    schema = *nlbtc::load_schema(schema_source, diagnostics);
    nlbtc::SourceFile typed("typed", nlbtc::read_file(kRoot + "/data/eval/typed_commands.tsv"));
    const nlbtc::Corpus corpus = nlbtc::read_corpus(typed, diagnostics);
    for (int line = 0; line < 10000; ++line) {
      commands += corpus.examples[static_cast<std::size_t>(line) % corpus.examples.size()].utterance;
      commands += '\n';
    }
  }
};

void BM_TenThousandLineFile(benchmark::State& state) {
  static const Fixture fixture;
  nlbtc::frontend::Options options;
  options.beam = static_cast<int>(state.range(0));
  for (auto _ : state) {
    nlbtc::SourceFile file("mission.txt", fixture.commands);
    nlbtc::DiagnosticList diagnostics;
    const nlbtc::ast::Program program =
        nlbtc::frontend::compile_commands(file, fixture.model, fixture.schema, options, diagnostics);
    const std::string xml = nlbtc::emit_xml(program, fixture.schema);
    benchmark::DoNotOptimize(xml.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 10000);
}
BENCHMARK(BM_TenThousandLineFile)->Arg(1)->Arg(5)->Unit(benchmark::kSecond)->Iterations(1);

// The latency of one typed command (text stage, beam search, parse, bind,
// validate), constrained (arg 1) or not (arg 0), beam 5: the typed commands in
// turn, one per iteration.
void BM_OneCommand(benchmark::State& state) {
  static const Fixture fixture;
  nlbtc::frontend::Options options;
  options.constrained = state.range(0) != 0;
  std::vector<std::string> lines;
  for (std::size_t start = 0, end; (end = fixture.commands.find('\n', start)) != std::string::npos && lines.size() < 50;
       start = end + 1) {
    lines.push_back(fixture.commands.substr(start, end - start));
  }
  std::size_t next = 0;
  for (auto _ : state) {
    nlbtc::SourceFile file("command.txt", lines[next++ % lines.size()]);
    nlbtc::DiagnosticList diagnostics;
    const nlbtc::ast::Program program =
        nlbtc::frontend::compile_commands(file, fixture.model, fixture.schema, options, diagnostics);
    benchmark::DoNotOptimize(program.forms.data());
  }
}
BENCHMARK(BM_OneCommand)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
