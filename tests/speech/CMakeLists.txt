# Speech input (issue 13). The LM generator and WAV tests always run; the tests
# that hear audio need PocketSphinx and synthesize their recordings with
# espeak-ng and sox (scripts/install-deps.sh installs all three).
nlbtc_add_test(speech_model_test SOURCES speech_model_test.cpp LIBS nlbtc_speech_model nlbtc_schema nlbtc_io)
nlbtc_add_test(wav_test SOURCES wav_test.cpp LIBS nlbtc_speech)
target_compile_definitions(wav_test PRIVATE NLBTC_EXPECT_POCKETSPHINX=$<BOOL:${NLBTC_HAVE_POCKETSPHINX}>)
nlbtc_add_test(speech_command_test SOURCES speech_command_test.cpp LIBS nlbtc_speech_command)
nlbtc_add_test(cepstral_spread_test SOURCES cepstral_spread_test.cpp LIBS nlbtc_speech)
target_include_directories(cepstral_spread_test PRIVATE ${PROJECT_SOURCE_DIR}/src/speech)
target_compile_definitions(cepstral_spread_test PRIVATE NLBTC_EXPECT_POCKETSPHINX=$<BOOL:${NLBTC_HAVE_POCKETSPHINX}>)

set(cmudict /usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict)
if(EXISTS ${cmudict})
  # The shipped model/robot.lm and robot.dic are what `nlbtc speech-model` writes from the shipped sources.
  # Cross-compiled, the binary runs through the emulator (qemu), as in nlbtc_add_test.
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " speech_emulator)
  add_test(NAME SpeechModel.ShippedFilesAreUpToDate
           COMMAND ${CMAKE_COMMAND} -DNLBTC=$<TARGET_FILE:nlbtc> "-DEMULATOR=${speech_emulator}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regenerated -P ${CMAKE_CURRENT_SOURCE_DIR}/regenerate.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

find_program(ESPEAK_NG espeak-ng)
find_program(SOX sox)
if(NLBTC_HAVE_POCKETSPHINX AND ESPEAK_NG AND SOX)
  nlbtc_add_test(listen_test SOURCES listen_test.cpp LIBS nlbtc_io nlbtc_speech)
  target_compile_definitions(listen_test PRIVATE ESPEAK_NG="${ESPEAK_NG}" SOX="${SOX}")
  add_dependencies(listen_test nlbtc)
elseif(NLBTC_HAVE_POCKETSPHINX)
  message(WARNING "PocketSphinx found but not espeak-ng and sox: listen_test (real audio) is not built")
endif()

# `nlbtc listen --mic` (include/nlbtc/microphone.hpp): recording rules on replayed frames, and the command through
# ALSA's null and file devices when this build has ALSA (no microphone needed).
if(NLBTC_HAVE_POCKETSPHINX AND ESPEAK_NG AND SOX)
  nlbtc_add_test(microphone_test SOURCES microphone_test.cpp LIBS nlbtc_microphone nlbtc_io)
  target_compile_definitions(microphone_test PRIVATE ESPEAK_NG="${ESPEAK_NG}" SOX="${SOX}"
                             NLBTC_EXPECT_ALSA=$<BOOL:${NLBTC_HAVE_ALSA}>)
  add_dependencies(microphone_test nlbtc)
endif()
