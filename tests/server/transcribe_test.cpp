// POST /api/transcribe and GET /api/speech through real HTTP: a spoken command
// (espeak-ng + sox at test time) is heard, and every recording that must never
// give words -- silence, noise, music, a truncated WAV, a file that is not a
// WAV, one over the size limit, the wrong Content-Type -- gets its exact JSON
// error and HTTP status. A server without speech says so (501). The suites are
// named Server*, as CI leaves the HTTP tests out under qemu-aarch64.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "nlbtc/io.hpp"
#include "nlbtc/speech_command.hpp"
#include "running_server.hpp"

namespace nlbtc {
namespace {

using nlohmann::json;
using test::Answer;
using test::get;
using test::post_to;
using test::RunningServer;

Answer transcribe(const RunningServer& s, const std::string& wav, const std::string& type = "audio/wav") {
  return post_to(s, "/api/transcribe", wav, type);
}

TEST(ServerTranscribeWithoutSpeech, Is501AndTheSpeechEndpointSaysWhy) {
  RunningServer s;
  const Answer a = transcribe(s, "RIFF");
  EXPECT_EQ(a.status, 501) << a.raw;
  EXPECT_EQ(a.body, json({{"ok", false},
                          {"error", "no speech input on this server: this server was started without speech recognition"}}));
  SpeechInput off;
  off.unavailable = "speech input was turned off (nlbtc serve --no-speech)";
  RunningServer t({}, off);
  EXPECT_EQ(get(t, "/api/speech").body,
            json({{"available", false}, {"reason", "speech input was turned off (nlbtc serve --no-speech)"}}));
  EXPECT_EQ(transcribe(t, "RIFF").body["error"],
            "no speech input on this server: speech input was turned off (nlbtc serve --no-speech)");
}

#if NLBTC_EXPECT_POCKETSPHINX
SpeechInput shipped_speech() {
  static const std::shared_ptr<const speech::Recognizer> recognizer = [] {
    speech::RecognizerOptions options;
    options.language_model = std::string(NLBTC_SOURCE_DIR) + "/model/robot.lm";
    options.dictionary = std::string(NLBTC_SOURCE_DIR) + "/model/robot.dic";
    options.alternatives = 10;  // as nlbtc serve
    return std::make_shared<const speech::Recognizer>(speech::Recognizer::load(options));
  }();
  return {recognizer, ""};
}

class ServerTranscribe : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("nlbtc-transcribe-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The WAV bytes a shell command writes to `name` (espeak-ng, sox).
  std::string made(const std::string& command, const std::string& name) const {
    const int status = std::system((command + " 2>" + path("tool-stderr.txt")).c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << "\n" << read_file(path("tool-stderr.txt"));
    return read_file(path(name));
  }
  std::string said(const std::string& words) const {
    (void)made(std::string(ESPEAK_NG) + " -v en-us+klatt2 -s 150 -w " + path("raw.wav") + " '" + words + "'", "raw.wav");
    return made(std::string(SOX) + " -R -q " + path("raw.wav") + " -r 16000 -c 1 -b 16 " + path("said.wav") + " pad 0.3 0.3",
                "said.wav");
  }
  std::string sox(const std::string& effects, const std::string& name) const {
    return made(std::string(SOX) + " -n -r 16000 -b 16 -c 1 " + path(name) + " " + effects, name);
  }

  void expect_refused(const RunningServer& s, const std::string& wav, const std::string& hearing,
                      const std::string& error) const {
    const Answer a = transcribe(s, wav);
    EXPECT_EQ(a.status, 422) << a.raw;
    EXPECT_EQ(a.body["ok"], false) << a.raw;
    EXPECT_EQ(a.body["hearing"], hearing) << a.raw;
    EXPECT_EQ(a.body["command"], "") << a.raw;  // never words to compile
    EXPECT_EQ(a.body["error"], error) << a.raw;
  }

  std::filesystem::path dir_;
};

TEST_F(ServerTranscribe, ASpokenCommandIsHeardAndItsWordsReturned) {
  RunningServer s({}, shipped_speech());
  const Answer a = transcribe(s, said("go forward three meters then say hello"));
  ASSERT_EQ(a.status, 200) << a.raw;
  EXPECT_EQ(a.content_type, "application/json; charset=utf-8");
  EXPECT_EQ(a.body["ok"], true);
  EXPECT_EQ(a.body["hearing"], "command");
  EXPECT_EQ(a.body["heard"], "go forward three meters then say hello");
  EXPECT_EQ(a.body["command"], "go forward 3 meters then say hello");
  EXPECT_GE(a.body["confidence"].get<double>(), 0.2);
  EXPECT_LE(a.body["confidence"].get<double>(), 1.0);
  EXPECT_FALSE(a.body.contains("error"));
  EXPECT_EQ(a.body["hypothesis"], 1);
  // The same function as `nlbtc listen`, to the confidence: each recording gets a fresh decoder stream, so
  // what was heard before does not change how this one is heard.
  const speech::HeardCommand direct = speech::hear_command(
      *shipped_speech().recognizer, test::shipped(), said("go forward three meters then say hello"), "x");
  EXPECT_EQ(a.body["heard"], direct.heard.words);
  EXPECT_NEAR(a.body["confidence"].get<double>(), direct.heard.confidence, 0.0005);  // JSON rounds to 3 places
  const Answer speech = get(s, "/api/speech");
  EXPECT_EQ(speech.body, json({{"available", true}, {"sample_rate", 16000}, {"max_bytes", 3840044}, {"max_seconds", 120.0}}));
}

TEST_F(ServerTranscribe, SilenceNoiseAndMusicAre422WithWhy) {
  RunningServer s({}, shipped_speech());
  expect_refused(s, sox("trim 0 2", "silence.wav"), "silence", "no speech heard: the recording is silent");
  const std::string nothing = "no command heard (the audio has sound but no words the robot knows)";
  expect_refused(s, sox("synth 3 whitenoise vol 0.3", "noise.wav"), "nothing_heard", nothing);
  expect_refused(s,
                 sox("synth 0.4 pluck C4 : synth 0.4 pluck E4 : synth 0.4 pluck G4 : synth 0.4 pluck C5 : synth 0.8 sine 440",
                     "music.wav"),
                 "nothing_heard", nothing);
  expect_refused(s, speech::encode_wav(speech::Audio{std::vector<std::int16_t>(1000, 0)}), "silence",
                 "the recording is too short to hold a command (62 ms)");
}

TEST_F(ServerTranscribe, LowConfidenceIs422WithTheWordsHeard) {
  SpeechInput strict = shipped_speech();
  speech::RecognizerOptions options;
  options.language_model = std::string(NLBTC_SOURCE_DIR) + "/model/robot.lm";
  options.dictionary = std::string(NLBTC_SOURCE_DIR) + "/model/robot.dic";
  options.min_confidence = 1.0;
  strict.recognizer = std::make_shared<const speech::Recognizer>(speech::Recognizer::load(options));
  RunningServer s({}, strict);
  // Heard word for word, 91% sure (stop 26's LM hears "go forward five meters", used until then, 100% sure).
  const Answer a = transcribe(s, said("go forward two meters"));
  EXPECT_EQ(a.status, 422) << a.raw;
  EXPECT_EQ(a.body["hearing"], "low_confidence");
  EXPECT_EQ(a.body["heard"], "go forward two meters");  // shown to the user, who may use it anyway
  EXPECT_EQ(a.body["error"].get<std::string>().substr(0, 35), "not sure what was said (confidence ") << a.raw;
  EXPECT_TRUE(a.body["error"].get<std::string>().ends_with("%, below 100%); say it again")) << a.raw;
}

TEST_F(ServerTranscribe, BadFilesGetClearErrors) {
  RunningServer s({}, shipped_speech());
  const std::string wav = said("go forward five meters");
  const Answer cut = transcribe(s, wav.substr(0, wav.size() / 2));
  EXPECT_EQ(cut.status, 400) << cut.raw;
  EXPECT_EQ(cut.body, json({{"ok", false},
                            {"error", "recording: truncated WAV: the data chunk says " + std::to_string(wav.size() - 44) +
                                          " bytes of audio, the file holds " + std::to_string(wav.size() / 2 - 44)}}));
  const Answer text = transcribe(s, "go forward five meters\n");
  EXPECT_EQ(text.status, 400) << text.raw;
  EXPECT_EQ(text.body["error"], "recording: not a WAV file (expected 'RIFF' ... 'WAVE' at the start, found 'go f')");
  const Answer empty = transcribe(s, "");
  EXPECT_EQ(empty.status, 400) << empty.raw;
  EXPECT_EQ(empty.body["error"], "recording: empty input (expected a WAV file: 'RIFF' ... 'WAVE')");
  const Answer type = transcribe(s, wav, "application/json");
  EXPECT_EQ(type.status, 415) << type.raw;
  EXPECT_EQ(type.body["error"], "Content-Type must be audio/wav (a WAV recording; got \"application/json\")");
  EXPECT_EQ(transcribe(s, wav, "audio/x-wav").status, 200);
  EXPECT_EQ(get(s, "/api/transcribe").status, 405);
}

TEST_F(ServerTranscribe, ARecordingOverTheLimitIs413) {
  ServerOptions options;
  options.max_audio_bytes = 32'000;
  RunningServer s(options, shipped_speech());
  const std::string wav = said("go forward five meters");
  const Answer a = transcribe(s, wav);
  EXPECT_EQ(a.status, 413) << a.raw;
  EXPECT_EQ(a.body, json({{"ok", false},
                          {"error", "the recording is " + std::to_string(wav.size()) +
                                        " bytes; at most 32000 are allowed (1 s of 16 kHz mono 16-bit audio)"}}));
  // The JSON endpoint keeps its own, smaller limit.
  ServerOptions json_limit;
  json_limit.max_body_bytes = 1000;
  RunningServer t(json_limit, shipped_speech());
  EXPECT_EQ(transcribe(t, wav).status, 200);
  EXPECT_EQ(test::post(t, json({{"text", std::string(2000, 'a')}}).dump()).status, 413);
}
#endif

}  // namespace
}  // namespace nlbtc
