// LF -> AST -> validated -> XML throughput on the seed LFs, single thread.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "nlbtc/codegen.hpp"
#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/sema.hpp"

namespace {

struct Corpus {
  std::vector<std::string> lfs;
  std::size_t bytes = 0;
  nlbtc::Schema schema;
};

// Every seed LF that compiles, corrected labels applied, loaded once.
const Corpus& seed_corpus() {
  static const Corpus corpus = [] {
    Corpus c;
    const std::string root = NLBTC_SOURCE_DIR;
    nlbtc::DiagnosticList diagnostics;
    nlbtc::SourceFile schema_source("robot.xml", nlbtc::read_file(root + "/data/schema/robot.xml"));
    c.schema = *nlbtc::load_schema(schema_source, diagnostics);
    for (const char* name : {"train", "test"}) {
      nlbtc::SourceFile data(name, nlbtc::read_file(root + "/data/seed/" + name + "_data.txt"));
      nlbtc::SourceFile fixes(name, nlbtc::read_file(root + "/data/corrections/" + name + ".tsv"));
      nlbtc::Corpus corpus = nlbtc::read_corpus(data, diagnostics);
      nlbtc::apply_corrections(corpus, nlbtc::read_corrections(fixes, diagnostics), fixes, diagnostics);
      for (const nlbtc::Example& example : corpus.examples) {
        c.lfs.push_back(example.logical_form);
        c.bytes += example.logical_form.size();
      }
    }
    return c;
  }();
  return corpus;
}

void BM_CompileSeedLfsToXml(benchmark::State& state) {
  const Corpus& corpus = seed_corpus();
  std::size_t xml_bytes = 0;
  for (auto _ : state) {
    for (const std::string& lf : corpus.lfs) {
      nlbtc::SourceFile source("lf", lf);
      nlbtc::DiagnosticList diagnostics;
      const nlbtc::ast::Program program = nlbtc::parse_lf(source, diagnostics);
      nlbtc::validate(program, corpus.schema, diagnostics);
      const std::string xml = nlbtc::emit_xml(program, corpus.schema);
      xml_bytes += xml.size();
      benchmark::DoNotOptimize(xml.data());
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * corpus.lfs.size()));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * corpus.bytes));
  state.counters["xml_bytes_per_lf"] =
      static_cast<double>(xml_bytes) / static_cast<double>(state.iterations() * corpus.lfs.size());
}
BENCHMARK(BM_CompileSeedLfsToXml)->Unit(benchmark::kMillisecond);

void BM_ParseOnly(benchmark::State& state) {
  const Corpus& corpus = seed_corpus();
  for (auto _ : state) {
    for (const std::string& lf : corpus.lfs) {
      nlbtc::SourceFile source("lf", lf);
      nlbtc::DiagnosticList diagnostics;
      benchmark::DoNotOptimize(nlbtc::parse_lf(source, diagnostics));
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * corpus.lfs.size()));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * corpus.bytes));
}
BENCHMARK(BM_ParseOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
