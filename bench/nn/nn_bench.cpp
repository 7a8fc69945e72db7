// Speed of the neural front end: one training epoch on the seed training set,
// per-utterance latency (batch 1, one thread) greedy and beam-5, model load.
// The 90-epoch wall time and peak RSS are measured on the CLI itself:
//   /usr/bin/time -v ./nlbtc train --train data/seed/train_data.txt --out /tmp/m.nlbtc
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>

#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/nn.hpp"

namespace {

using namespace nlbtc;

std::vector<nn::TrainingPair> load_pairs(const std::string& relative) {
  const std::string path = std::string(NLBTC_SOURCE_DIR) + "/" + relative;
  SourceFile source(path, read_file(path));
  DiagnosticList diagnostics;
  std::vector<nn::TrainingPair> pairs;
  for (const Example& e : read_corpus(source, diagnostics).examples) pairs.push_back({e.utterance, e.logical_form});
  return pairs;
}

const std::string kShippedModel = std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc";

void train_epoch_benchmark(benchmark::State& state, nn::Cell cell, bool copy = false) {
  const std::vector<nn::TrainingPair> train = load_pairs("data/seed/train_data.txt");
  nn::TrainOptions options;
  options.epochs = 1;
  options.threads = static_cast<int>(state.range(0));
  options.model.cell = cell;
  options.model.copy = copy;
  for (auto _ : state) benchmark::DoNotOptimize(nn::train(train, {}, options));
  state.SetLabel(std::to_string(train.size()) + " examples, paper settings" +
                 (cell == nn::Cell::lstm ? ", --cell lstm" : "") + (copy ? ", --copy" : ""));
}
void BM_TrainEpoch(benchmark::State& state) { train_epoch_benchmark(state, nn::Cell::gru); }
void BM_TrainEpochLstm(benchmark::State& state) { train_epoch_benchmark(state, nn::Cell::lstm); }
void BM_TrainEpochCopy(benchmark::State& state) { train_epoch_benchmark(state, nn::Cell::gru, true); }
void BM_TrainEpochLstmCopy(benchmark::State& state) { train_epoch_benchmark(state, nn::Cell::lstm, true); }
BENCHMARK(BM_TrainEpoch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_TrainEpochLstm)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_TrainEpochCopy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_TrainEpochLstmCopy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void decode_benchmark(benchmark::State& state, int beam) {
  if (!std::filesystem::exists(kShippedModel)) {
    state.SkipWithError("model/robot.nlbtc is missing");
    return;
  }
  const nn::Model model = nn::Model::load(kShippedModel);
  const std::vector<nn::TrainingPair> test = load_pairs("data/seed/test_data.txt");
  std::vector<std::vector<std::string>> inputs;
  for (const nn::TrainingPair& p : test) inputs.push_back(nn::tokenize(p.source));
  nn::DecodeOptions options;
  options.beam_size = beam;
  // Every iteration decodes the whole test set, so runs of different lengths
  // time the same utterances and medians are comparable.
  std::size_t tokens = 0;
  for (auto _ : state) {
    for (const auto& input : inputs) {
      const auto best = model.decode(input, options);
      tokens += best.empty() ? 0 : best.front().tokens.size();
    }
  }
  const auto n = static_cast<double>(inputs.size());
  state.counters["per_utterance"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["output_tokens"] =
      benchmark::Counter(static_cast<double>(tokens) / n, benchmark::Counter::kAvgIterations);
}
void BM_DecodeGreedy(benchmark::State& state) { decode_benchmark(state, 1); }
void BM_DecodeBeam5(benchmark::State& state) { decode_benchmark(state, 5); }
BENCHMARK(BM_DecodeGreedy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeBeam5)->Unit(benchmark::kMicrosecond);

void BM_ModelLoad(benchmark::State& state) {
  if (!std::filesystem::exists(kShippedModel)) {
    state.SkipWithError("model/robot.nlbtc is missing");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(nn::Model::load(kShippedModel));
  state.SetLabel(std::to_string(std::filesystem::file_size(kShippedModel)) + " bytes");
}
BENCHMARK(BM_ModelLoad)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
