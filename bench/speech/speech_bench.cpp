// Recognizes a list of WAV files with one Recognizer (loaded once) and reports
// word error rate against the reference words, the real-time factor (CPU time
// of recognition / audio duration, one thread) and peak memory.
//
//   speech_bench --lm model/robot.lm --dict model/robot.dic --list LIST [--setting -lw=8] [--noise-floor DB] [--out HEARD.tsv]
//                [--spread-narrowing 0|1] [--silence-around SECONDS]
//                [--alternatives N [--alternatives-out ALL.tsv]] [--warps 1.1,1.2|none] [--rewarp-below 0.5]
//   speech_bench --spoken-form < typed.txt      what a person says for each typed line (spoken_form)
//   speech_bench --spoken-form-with-pauses      the same with "," where a speaker pauses (commas, semicolons)
//   speech_bench --command-form < spoken.txt    what listen compiles for it, numbers as digits
//
// LIST: one "WAV<TAB>reference words<TAB>rest" line per recording; HEARD.tsv gets
// "WAV<TAB>what was heard (digits)<TAB>hearing<TAB>confidence<TAB>words<TAB>rest" for run.sh to score.
// With --alternatives N > 1 the N best hypotheses are judged by the compiler as `nlbtc listen` does
// (nlbtc::speech::choose_command; default model and schema) and the chosen one is "what was heard"; the error
// rate is that of the chosen words. ALL.tsv gets every hypothesis, "WAV<TAB>k<TAB>confidence<TAB>compiles
// (0/1)<TAB>command<TAB>words<TAB>rest<TAB>tree", for trying other choices offline; tree names the XML it
// compiles to (a hash, "-" when it compiles to none), so that hypotheses of one tree can be told apart offline.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "nlbtc/compiler.hpp"
#include "nlbtc/speech.hpp"
#include "nlbtc/speech_command.hpp"
#include "nlbtc/speech_model.hpp"

namespace {

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::size_t edit_distance(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min<std::size_t>({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// FNV-1a: a name for a tree that is the same in every run.
std::string tree_name(const std::string& xml) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : xml) h = (h ^ c) * 1099511628211ull;
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

const char* hearing_name(nlbtc::speech::Hearing h) {
  switch (h) {
    case nlbtc::speech::Hearing::Command: return "command";
    case nlbtc::speech::Hearing::Silence: return "silence";
    case nlbtc::speech::Hearing::NothingHeard: return "nothing";
    case nlbtc::speech::Hearing::LowConfidence: return "unsure";
  }
  return "?";
}

// NAME.wav's cepstra as the decoder sees them, as DIR/NAME.mfc: Sphinx's feature file (a 32-bit count of the
// floats, then the floats, 13 a frame, in this machine's byte order; sphinxtrain's bw reads either order).
void write_cepstra(const nlbtc::speech::Recognizer& recognizer, const std::string& bytes, const std::string& wav,
                   const std::string& dir) {
  std::string name = wav.substr(wav.find_last_of('/') + 1);
  name = name.substr(0, name.rfind('.'));
  const auto frames = recognizer.cepstra(nlbtc::speech::decode_wav(bytes, wav));
  std::ofstream out(dir + "/" + name + ".mfc", std::ios::binary);
  const auto count = static_cast<std::int32_t>(frames.size() * nlbtc::speech::Recognizer::kCepstra);
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  for (const auto& frame : frames) out.write(reinterpret_cast<const char*>(frame.data()), sizeof frame);
  if (!out) throw std::runtime_error(dir + "/" + name + ".mfc: cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--spoken-form") {
    for (std::string line; std::getline(std::cin, line);) std::cout << nlbtc::speech::spoken_form(line) << "\n";
    return 0;
  }
  if (argc == 2 && std::string(argv[1]) == "--spoken-form-with-pauses") {  // what espeak-ng is given
    for (std::string line; std::getline(std::cin, line);) std::cout << nlbtc::speech::spoken_form(line, true) << "\n";
    return 0;
  }
  if (argc == 2 && std::string(argv[1]) == "--command-form") {  // what listen compiles for those words
    for (std::string line; std::getline(std::cin, line);) std::cout << nlbtc::speech::words_to_numbers(line) << "\n";
    return 0;
  }
  nlbtc::speech::RecognizerOptions options;
  std::string list_path, out_path, all_path, warp_path, cepstra_dir;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--lm") options.language_model = value;
    else if (flag == "--dict") options.dictionary = value;
    else if (flag == "--acoustic-means") options.acoustic_means = value == "none" ? "" : value;  // as listen's (model/robot.means)
    else if (flag == "--cepstra-out") cepstra_dir = value;  // DIR/NAME.mfc for each NAME.wav (adapt.sh)
    else if (flag == "--list") list_path = value;
    else if (flag == "--out") out_path = value;
    else if (flag == "--min-confidence") options.min_confidence = std::stod(value);
    else if (flag == "--noise-floor") options.noise_floor_db = std::stod(value);
    else if (flag == "--spread-narrowing") options.narrow_cepstral_spread = value == "1";  // 0: the cepstra as made
    else if (flag == "--silence-around") options.silence_around_seconds = std::stod(value);  // 0: as recorded
    else if (flag == "--alternatives") options.alternatives = std::stoi(value);
    else if (flag == "--alternatives-out") all_path = value;
    else if (flag == "--warps") {  // 1.1,1.2 or none: the warped passes tried when unsure (RecognizerOptions::warps)
      options.warps.clear();
      std::istringstream list_of(value);
      for (std::string w; value != "none" && std::getline(list_of, w, ',');) options.warps.push_back(std::stod(w));
    } else if (flag == "--rewarp-below") options.rewarp_below = std::stod(value);
    else if (flag == "--vtln") {  // 0.88,0.94,1,1.06: maximum-likelihood warp grid (RecognizerOptions::vtln_warps)
      std::istringstream list_of(value);
      for (std::string w; value != "none" && std::getline(list_of, w, ',');) options.vtln_warps.push_back(std::stod(w));
    } else if (flag == "--vtln-below") options.vtln_below = std::stod(value);
    else if (flag == "--vtln-keep-surer") options.vtln_keep_surer = value == "1";
    else if (flag == "--vtln-decode-down") options.vtln_decode_down = value == "1";
    else if (flag == "--warp-out") warp_path = value;
    else if (flag == "--setting") {
      const std::size_t eq = value.find('=');
      options.decoder_settings.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    } else {
      std::cerr << "speech_bench: unknown flag " << flag << "\n";
      return 2;
    }
  }
  std::ifstream list(list_path);
  if (!list) {
    std::cerr << "speech_bench: cannot read --list " << list_path << "\n";
    return 2;
  }
  const nlbtc::speech::Recognizer recognizer = nlbtc::speech::Recognizer::load(options);
  std::optional<nlbtc::Compiler> compiler;
  if (options.alternatives > 1) compiler = nlbtc::Compiler::load();
  std::ofstream out, all;
  if (!out_path.empty()) out.open(out_path);
  if (!all_path.empty()) all.open(all_path);
  std::ofstream warps_out;  // WAV, the warp heard, then warp:score for every warp aligned
  if (!warp_path.empty()) warps_out.open(warp_path);
  double choose_seconds = 0;
  std::size_t errors = 0, reference_words = 0, utterances = 0, exact = 0, usable = 0;
  // Per voice and speed: the file name without its leading "N-" and extension (run.sh names them so).
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_group;  // group -> (errors, reference words)
  double audio = 0, cpu = 0;
  std::map<double, std::size_t> by_warp;  // the warp of the pass heard -> recordings
  for (std::string line; std::getline(list, line);) {
    if (line.empty()) continue;
    const std::size_t tab = line.find('\t');
    const std::size_t tab2 = line.find('\t', tab + 1);
    const std::string wav = line.substr(0, tab);
    const std::string reference = line.substr(tab + 1, tab2 == std::string::npos ? std::string::npos : tab2 - tab - 1);
    const std::string rest = tab2 == std::string::npos ? "" : line.substr(tab2 + 1);
    std::ifstream in(wav, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    if (!cepstra_dir.empty()) write_cepstra(recognizer, bytes.str(), wav, cepstra_dir);
    const nlbtc::speech::Transcript recognized = recognizer.transcribe_wav(bytes.str(), wav);
    nlbtc::speech::Transcript heard = recognized;
    if (warps_out) {
      warps_out << wav << '\t' << recognized.warp;
      for (const auto& [warp, score] : recognized.alignment_scores) warps_out << '\t' << warp << ':' << score;
      warps_out << '\n';
    }
    if (compiler) {
      const auto started = std::chrono::steady_clock::now();
      heard = nlbtc::speech::choose_command(*compiler, recognized, options.min_confidence, wav).heard;
      choose_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      for (std::size_t k = 0; all && k < recognized.alternatives.size(); ++k) {
        const nlbtc::speech::Hypothesis& h = recognized.alternatives[k];
        const nlbtc::CompileResult r = compiler->compile_text(h.command, wav);
        const bool compiles = r.ok() && r.has_output();
        all << wav << '\t' << k << '\t' << h.confidence << '\t' << compiles << '\t' << h.command << '\t' << h.words
            << '\t' << rest << '\t' << (compiles ? tree_name(r.xml) : "-") << '\n';
      }
    }
    const std::vector<std::string> ref = words(reference), hyp = words(heard.words);
    const std::size_t e = edit_distance(ref, hyp);
    errors += e;
    reference_words += ref.size();
    {
      std::string group = wav.substr(wav.find_last_of('/') + 1);
      group = group.substr(group.find('-') + 1);
      group = group.substr(0, group.rfind('.'));
      by_group[group].first += e;
      by_group[group].second += ref.size();
    }
    exact += e == 0;
    usable += heard.usable();
    ++utterances;
    ++by_warp[heard.warp];
    audio += heard.audio_seconds;
    cpu += heard.decode_seconds;
    if (out) out << wav << '\t' << heard.command << '\t' << hearing_name(heard.hearing) << '\t' << heard.confidence << '\t' << heard.words << '\t' << rest << '\n';
    if (e) std::cerr << wav << "\n  said:  " << reference << "\n  heard: " << heard.words << "\n";
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("utterances %zu  reference words %zu  word errors %zu  WER %.2f%%  sentences exact %.1f%%\n", utterances,
              reference_words, errors, reference_words ? 100.0 * errors / reference_words : 0.0,
              utterances ? 100.0 * exact / utterances : 0.0);
  std::printf("usable (confidence >= %.2f) %zu  audio %.1f s  recognition CPU %.1f s  real-time factor %.3f  peak RSS %ld MB\n",
              options.min_confidence, usable, audio, cpu, audio > 0 ? cpu / audio : 0.0, usage.ru_maxrss / 1024);
  if (by_group.size() > 1)
    for (const auto& [group, counts] : by_group)
      std::printf("  WER %-22s %.2f%% (%zu / %zu words)\n", group.c_str(),
                  counts.second ? 100.0 * counts.first / counts.second : 0.0, counts.first, counts.second);
  if (by_warp.size() > 1 || !options.warps.empty())
    for (const auto& [warp, count] : by_warp) std::printf("  heard with warp %.2f: %zu recordings\n", warp, count);
  if (compiler)
    std::printf("hypotheses judged by the compiler: up to %d per recording, choosing took %.1f s (wall)\n",
                options.alternatives, choose_seconds);
  return 0;
}
