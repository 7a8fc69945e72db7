// WAV decoding: what nlbtc listen accepts, resamples, and refuses (and how it says so).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "nlbtc/speech.hpp"

namespace nlbtc::speech {
namespace {

void put32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put16(std::string& s, std::uint16_t v) {
  s += static_cast<char>(v & 0xFF);
  s += static_cast<char>(v >> 8);
}

// A WAV header (format, channels, rate, bits) and `data`, with the data size given or the true one.
std::string wav(std::uint16_t format, std::uint16_t channels, std::uint32_t rate, std::uint16_t bits,
                const std::string& data, std::optional<std::uint32_t> data_size = std::nullopt) {
  std::string s = "RIFF";
  put32(s, static_cast<std::uint32_t>(36 + data.size()));
  s += "WAVEfmt ";
  put32(s, 16);
  put16(s, format);
  put16(s, channels);
  put32(s, rate);
  put32(s, rate * channels * bits / 8);
  put16(s, static_cast<std::uint16_t>(channels * bits / 8));
  put16(s, bits);
  s += "data";
  put32(s, data_size.value_or(static_cast<std::uint32_t>(data.size())));
  return s + data;
}

std::string pcm16(const std::vector<std::int16_t>& samples) {
  std::string s;
  for (std::int16_t v : samples) put16(s, static_cast<std::uint16_t>(v));
  return s;
}

std::string message_of(std::string_view bytes) {
  try {
    (void)decode_wav(bytes, "in.wav");
  } catch (const AudioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Wav, SixteenKilohertzMonoIsTakenAsItIs) {
  const Audio audio = decode_wav(wav(1, 1, 16000, 16, pcm16({0, 1000, -1000, 32767, -32768})), "in.wav");
  EXPECT_EQ(audio.samples, (std::vector<std::int16_t>{0, 1000, -1000, 32767, -32768}));
  EXPECT_EQ(audio.source_rate, 16000);
}

TEST(Wav, EncodeDecodeRoundTrip) {
  Audio audio;
  for (int i = 0; i < 1600; ++i) audio.samples.push_back(static_cast<std::int16_t>(8000 * std::sin(i * 0.1)));
  EXPECT_EQ(decode_wav(encode_wav(audio), "x.wav").samples, audio.samples);
}

TEST(Wav, StereoIsMixedDownAndOtherBitDepthsScaled) {
  EXPECT_EQ(decode_wav(wav(1, 2, 16000, 16, pcm16({1000, 3000, -200, -400})), "s.wav").samples,
            (std::vector<std::int16_t>{2000, -300}));
  EXPECT_EQ(decode_wav(wav(1, 1, 16000, 8, std::string("\x80\xC0\x40", 3)), "8.wav").samples,
            (std::vector<std::int16_t>{0, 16384, -16384}));
  std::string floats;
  for (float f : {0.5f, -0.25f}) {
    std::uint32_t raw;
    std::memcpy(&raw, &f, 4);
    put32(floats, raw);
  }
  EXPECT_EQ(decode_wav(wav(3, 1, 16000, 32, floats), "f.wav").samples, (std::vector<std::int16_t>{16384, -8192}));
}

TEST(Wav, OtherRatesAreResampledToSixteenKilohertz) {
  std::vector<std::int16_t> tone;
  for (int i = 0; i < 8000; ++i) tone.push_back(static_cast<std::int16_t>(10000 * std::sin(2 * M_PI * 440 * i / 8000.0)));
  const Audio up = decode_wav(wav(1, 1, 8000, 16, pcm16(tone)), "8k.wav");
  EXPECT_EQ(up.source_rate, 8000);
  EXPECT_EQ(up.samples.size(), 16000u);
  // Still a 440 Hz tone of the same loudness (away from the edges).
  double energy = 0;
  for (std::size_t i = 1000; i < 15000; ++i) energy += static_cast<double>(up.samples[i]) * up.samples[i];
  EXPECT_NEAR(std::sqrt(energy / 14000), 10000 / std::sqrt(2.0), 200);
  std::vector<std::int16_t> long_tone(44100, 0);
  EXPECT_EQ(decode_wav(wav(1, 1, 44100, 16, pcm16(long_tone)), "44k.wav").samples.size(), 16000u);
}

TEST(Wav, StreamedSizeMeansUpToTheEnd) {
  // arecord writing to a pipe cannot go back to fill in the size.
  EXPECT_EQ(decode_wav(wav(1, 1, 16000, 16, pcm16({1, 2, 3}), 0xFFFFFFFFu), "pipe").samples.size(), 3u);
  EXPECT_EQ(decode_wav(wav(1, 1, 16000, 16, pcm16({1, 2, 3}), 0x7FFFFFFFu), "pipe").samples.size(), 3u);
}

TEST(Wav, WhatIsNotAWavSaysWhatItIs) {
  EXPECT_EQ(message_of(""), "in.wav: empty input (expected a WAV file: 'RIFF' ... 'WAVE')");
  EXPECT_EQ(message_of("find the red buoy\n"),
            "in.wav: not a WAV file (expected 'RIFF' ... 'WAVE' at the start, found 'find')");
  EXPECT_EQ(message_of(std::string("RIFF\x10\0\0\0AVI LIST", 16)),
            "in.wav: not a WAV file: a RIFF file of type 'AVI ' (expected 'WAVE')");
  EXPECT_EQ(message_of(std::string("\x89PNG\r\n\x1a\n....", 12)),
            "in.wav: not a WAV file (expected 'RIFF' ... 'WAVE' at the start, found '?PNG')");
}

TEST(Wav, TruncatedAndMalformedFilesAreRefused) {
  const std::string whole = wav(1, 1, 16000, 16, pcm16(std::vector<std::int16_t>(100, 7)));
  EXPECT_EQ(message_of(whole.substr(0, whole.size() - 50)),
            "in.wav: truncated WAV: the data chunk says 200 bytes of audio, the file holds 150");
  EXPECT_EQ(message_of(whole.substr(0, 36)), "in.wav: truncated WAV: no 'data' chunk (the file ends after the header)");
  EXPECT_EQ(message_of(whole.substr(0, 30)), "in.wav: truncated WAV: the 'fmt ' chunk says 16 bytes, the file holds 10");
  EXPECT_EQ(message_of(whole.substr(0, 14)), "in.wav: truncated WAV: a chunk header is cut off at byte 12");
  EXPECT_EQ(message_of(wav(2, 1, 16000, 4, "abcd")),
            "in.wav: unsupported WAV encoding (format 2, 4 bits); expected PCM 16-bit (or 8/24/32-bit PCM, 32-bit float)");
  EXPECT_EQ(message_of(wav(1, 1, 96000, 16, pcm16({1}))),
            "in.wav: unsupported sample rate 96000 Hz (expected 16000 Hz; 8000 to 48000 are resampled)");
  EXPECT_EQ(message_of(wav(1, 0, 16000, 16, pcm16({1}))), "in.wav: malformed WAV: 0 channels");
  std::string no_format = "RIFF";
  put32(no_format, 12);
  no_format += "WAVEdata";
  put32(no_format, 0);
  EXPECT_EQ(message_of(no_format), "in.wav: malformed WAV: no 'fmt ' chunk before the audio");
}

TEST(Wav, OverlongRecordingsAreRefused) {
  const std::string data(static_cast<std::size_t>(8000 * 2 * 121), '\0');
  EXPECT_EQ(message_of(wav(1, 1, 8000, 16, data)), "in.wav: the recording is 121 s long; at most 120 s is recognized");
}

double rms(const std::vector<std::int16_t>& samples, std::size_t begin, std::size_t end) {
  double energy = 0;
  for (std::size_t i = begin; i < end; ++i) energy += static_cast<double>(samples[i]) * samples[i];
  return std::sqrt(energy / static_cast<double>(end - begin));
}

// Half a second of digital silence, then a second of a 440 Hz tone, as a synthesized voice gives.
Audio tone_after_silence(double amplitude, double noise = 0) {
  Audio audio;
  for (int i = 0; i < 24000; ++i) {
    const double tone = i < 8000 ? 0 : amplitude * std::sin(2 * 3.14159265358979 * 440 * i / 16000.0);
    const double hiss = noise * ((i * 7919 % 2003) / 1001.0 - 1);  // a fixed pseudo-noise, mean about 0
    audio.samples.push_back(static_cast<std::int16_t>(std::lround(tone + hiss)));
  }
  return audio;
}

TEST(NoiseFloor, SilenceGetsNoiseTheGivenDecibelsUnderTheLevel) {
  const Audio clean = tone_after_silence(10000);
  const Audio floored = with_noise_floor(clean, 22);
  ASSERT_EQ(floored.samples.size(), clean.samples.size());
  const double level = rms(clean.samples, 0, clean.samples.size());
  const double floor_db = 20 * std::log10(rms(floored.samples, 0, 8000) / level);
  EXPECT_NEAR(floor_db, -22.0, 0.3);
  // The tone is still there, under the same noise.
  const double tone_db = 20 * std::log10(rms(floored.samples, 8000, 24000) / rms(clean.samples, 8000, 24000));
  EXPECT_NEAR(tone_db, 0.0, 0.2);
  // Deterministic: the same audio gets the same noise.
  EXPECT_EQ(with_noise_floor(clean, 22).samples, floored.samples);
}

TEST(NoiseFloor, ARecordingWithARoomsNoiseIsLeftAsItIs) {
  const Audio roomy = tone_after_silence(10000, 1500);  // a hiss in every frame, louder than the wanted floor
  EXPECT_EQ(with_noise_floor(roomy, 22).samples, roomy.samples);
  const Audio clean = tone_after_silence(10000);
  EXPECT_EQ(with_noise_floor(clean, 0).samples, clean.samples);
  EXPECT_EQ(with_noise_floor(Audio{}, 22).samples, std::vector<std::int16_t>{});
}

TEST(NoiseFloor, LoudSamplesClipInsteadOfWrappingAround) {
  Audio loud;
  for (int i = 0; i < 16000; ++i) loud.samples.push_back(i % 2 ? 32767 : -32768);
  for (int i = 0; i < 16000; ++i) loud.samples.push_back(0);
  const Audio floored = with_noise_floor(loud, 6);  // noise of up to about +-20,000 on full-scale samples
  int clipped_high = 0, clipped_low = 0;
  for (int i = 0; i < 16000; ++i) {
    EXPECT_EQ(floored.samples[i] > 0, i % 2 == 1) << "sample " << i << " wrapped around: " << floored.samples[i];
    clipped_high += floored.samples[i] == 32767;
    clipped_low += floored.samples[i] == -32768;
  }
  EXPECT_GT(clipped_high, 3000);  // about half of the 8,000 got noise pushing them further out
  EXPECT_GT(clipped_low, 3000);
}

// Frames 40 dB or more under the loudest count as quiet; each end gets what it lacks of the wanted quiet.
TEST(SilenceAround, TopsUpTheQuietAtEachEndToTheWantedLength) {
  const Audio recorded = tone_after_silence(10000);  // 0.5 s of silence, then 1 s of tone, nothing after it
  const Audio padded = with_silence_around(recorded, 0.3);
  ASSERT_EQ(padded.samples.size(), recorded.samples.size() + 4800);  // 0.3 s after; enough before already
  EXPECT_TRUE(std::equal(recorded.samples.begin(), recorded.samples.end(), padded.samples.begin()));
  EXPECT_TRUE(std::all_of(padded.samples.end() - 4800, padded.samples.end(), [](std::int16_t s) { return s == 0; }));

  const Audio longer = with_silence_around(recorded, 0.6);  // 0.1 s more before, 0.6 s after
  ASSERT_EQ(longer.samples.size(), recorded.samples.size() + 1600 + 9600);
  EXPECT_TRUE(std::all_of(longer.samples.begin(), longer.samples.begin() + 1600, [](std::int16_t s) { return s == 0; }));
  EXPECT_TRUE(std::equal(recorded.samples.begin(), recorded.samples.end(), longer.samples.begin() + 1600));

  // A hiss 46 dB under the tone is quiet; one 20 dB under it is not, so that end gets its 0.3 s.
  Audio hissed = recorded;
  for (int i = 0; i < 8000; ++i) hissed.samples[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(i % 2 ? 50 : -50);
  EXPECT_EQ(with_silence_around(hissed, 0.3).samples.size(), recorded.samples.size() + 4800);
  for (int i = 0; i < 8000; ++i) hissed.samples[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(i % 2 ? 707 : -707);
  EXPECT_EQ(with_silence_around(hissed, 0.3).samples.size(), recorded.samples.size() + 2 * 4800);

  EXPECT_EQ(with_silence_around(recorded, 0).samples, recorded.samples);
  EXPECT_EQ(with_silence_around(padded, 0.3).samples, padded.samples);  // enough at both ends: unchanged
}

TEST(Recognizer, AvailableExactlyWhenBuiltWithPocketSphinx) {
  EXPECT_EQ(recognizer_available(), NLBTC_EXPECT_POCKETSPHINX != 0);
  if (!recognizer_available()) {
    EXPECT_THROW((void)Recognizer::load({}), SpeechError);
  }
}

}  // namespace
}  // namespace nlbtc::speech
