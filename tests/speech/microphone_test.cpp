// `nlbtc listen --mic`: when a recording ends (RecordedFrames replayed through
// record(), the code the ALSA capture runs), and the whole command through real
// ALSA without a microphone: the `null` device (silence) and a PCM of the file
// plugin whose input is a command synthesized with espeak-ng, defined in an
// .asoundrc under a temporary HOME.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "nlbtc/io.hpp"
#include "../support/scratch_dir.hpp"
#include "nlbtc/microphone.hpp"

namespace {

namespace fs = std::filesystem;
using nlbtc::speech::Audio;
using nlbtc::speech::kSampleRate;
using nlbtc::speech::RecordedFrames;
using nlbtc::speech::RecordingRule;

using nlbtc::test::RunResult;

class Microphone : public nlbtc::test::ScratchDirTest {
 protected:
  Microphone() : ScratchDirTest("mic") {}

  // `words` said by espeak-ng's Klatt voice as 16 kHz mono 16-bit samples, with
  // `before` and `after` seconds of silence around them.
  std::vector<std::int16_t> say(const std::string& words, double before, double after) const {
    const std::string wav = path("said.wav"), raw = path("said.raw");
    shell(std::string(ESPEAK_NG) + " -v en-us+klatt2 -s 150 -w " + wav + " '" + words + "'");
    shell(std::string(SOX) + " -R -q " + wav + " -r 16000 -c 1 -b 16 -e signed-integer -t raw " + raw + " pad " +
          std::to_string(before) + " " + std::to_string(after));
    const std::string bytes = nlbtc::read_file(raw);
    std::vector<std::int16_t> samples(bytes.size() / 2);
    std::memcpy(samples.data(), bytes.data(), samples.size() * 2);
    return samples;
  }

  RunResult listen(const std::string& args) const {
    return capture("HOME=" + dir().string() + " " + NLBTC_TEST_EMULATOR + NLBTC_BINARY_DIR + "/nlbtc listen " + args +
                   " </dev/null");
  }
};

TEST_F(Microphone, WithoutATerminalTheRecordingEndsAtThePauseAfterSpeech) {
  const std::vector<std::int16_t> said = say("dive two meters", 0.5, 3.0);
  RecordedFrames frames(said);
  RecordingRule rule;
  rule.stop_at_pause = true;
  const Audio audio = nlbtc::speech::record(frames, rule);
  // Everything up to the pause, as it came: the words, and one second of the quiet after them (espeak-ng's own
  // trailing silence counts), to within a 50 ms read.
  std::size_t last_loud = 0;
  for (std::size_t i = 0; i < said.size(); ++i)
    if (std::abs(said[i]) > 1000) last_loud = i;
  const double words_end = static_cast<double>(last_loud) / kSampleRate;
  EXPECT_GE(audio.seconds(), words_end + 0.95);
  EXPECT_LE(audio.seconds(), words_end + 1.1);
  ASSERT_LE(audio.samples.size(), said.size());
  EXPECT_TRUE(std::equal(audio.samples.begin(), audio.samples.end(), said.begin()));
}

TEST_F(Microphone, SilenceRecordsUntilTheLimit) {
  RecordedFrames frames(std::vector<std::int16_t>(kSampleRate * 5, 0));
  RecordingRule rule;
  rule.stop_at_pause = true;  // no speech, so no pause after speech
  rule.max_seconds = 2;
  EXPECT_EQ(nlbtc::speech::record(frames, rule).samples.size(), 2u * kSampleRate);
}

TEST_F(Microphone, EnterEndsTheRecordingAndSoDoesTheEndOfTheSource) {
  RecordedFrames frames(std::vector<std::int16_t>(kSampleRate * 5, 7), kSampleRate);
  RecordingRule rule;
  int polls = 0;
  rule.stop_requested = [&] { return ++polls > 4; };  // four reads of 50 ms, then "Enter"
  EXPECT_EQ(nlbtc::speech::record(frames, rule).samples.size(), 4u * kSampleRate / 20);
  RecordedFrames short_source(std::vector<std::int16_t>(1234, 7));
  EXPECT_EQ(nlbtc::speech::record(short_source, RecordingRule{}).samples.size(), 1234u);
}

#if NLBTC_EXPECT_ALSA
TEST_F(Microphone, ACommandSpokenIntoAnAlsaDeviceIsHeardAndCompiled) {
  const std::vector<std::int16_t> said = say("dive two meters then turn left ninety degrees", 0.3, 0.5);
  std::ofstream(path("said.pcm"), std::ios::binary)
      .write(reinterpret_cast<const char*>(said.data()), static_cast<std::streamsize>(said.size() * 2));
  // ALSA's file plugin records its infile; after its end, the null slave's silence.
  std::ofstream(path(".asoundrc")) << "pcm.spoken {\n  type file\n  slave.pcm null\n  file \"/dev/null\"\n  infile \""
                                   << path("said.pcm") << "\"\n  format \"raw\"\n}\n";
  const RunResult r = listen("--mic --device spoken --seconds 8 --emit lf --save-recording " +
                             path("saved.wav"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "( seq ( move ( down lambda ( $0 ( 2 m ) ) ) ) ( move ( turn_left lambda ( $1 ( 90 deg ) ) ) ) )\n");
  const std::string first =
      "recording from spoken (no terminal to press Enter at): speak now; it stops at a 1 s pause after speech, at "
      "most 8 s\n";
  EXPECT_EQ(r.err.substr(0, first.size()), first);
  EXPECT_NE(r.err.find("\nheard: dive two meters then turn left ninety degrees  ("), std::string::npos) << r.err;
  // What ALSA delivered is the input, sample for sample, up to the pause that ended it.
  const Audio saved = nlbtc::speech::decode_wav(nlbtc::read_file(path("saved.wav")), "saved.wav");
  ASSERT_GT(saved.samples.size(), said.size() - kSampleRate / 2) << "the recording stopped before the words ended";
  const std::size_t common = std::min(saved.samples.size(), said.size());
  EXPECT_TRUE(std::equal(said.begin(), said.begin() + static_cast<std::ptrdiff_t>(common), saved.samples.begin()));
}

TEST_F(Microphone, TheNullDeviceIsSilenceAndAnUnknownDeviceIsNamed) {
  const RunResult silent = listen("--mic --device null --seconds 1");
  EXPECT_EQ(silent.exit_code, 1);
  EXPECT_EQ(silent.out, "");
  EXPECT_EQ(silent.err,
            "recording from null (no terminal to press Enter at): speak now; it stops at a 1 s pause after speech, at "
            "most 1 s\nrecorded 1.0 s\n"
            "nlbtc: error: microphone (null): no speech heard: the recording is silent; nothing compiled\n");
  const RunResult unknown = listen("--mic --device no_such_device");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("nlbtc: error: cannot open the ALSA capture device 'no_such_device': No such file or "
                             "directory (list them with `arecord -L`; choose one with --device)\n"),
            std::string::npos)
      << unknown.err;
}
#else
TEST_F(Microphone, WithoutAlsaMicSaysWhatToInstall) {
  const RunResult r = listen("--mic");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find(" (Debian")),
            "nlbtc: error: this nlbtc was built without ALSA, so it cannot record");
}
#endif

TEST_F(Microphone, MicAndAFileAreExclusiveAndOneIsNeeded) {
  EXPECT_EQ(listen("").err,
            "nlbtc: error: listen: give a WAV file, '-' (a WAV on standard input) or --mic (record from the microphone)\n");
  EXPECT_EQ(listen("some.wav --mic").exit_code, 2);
}

}  // namespace
