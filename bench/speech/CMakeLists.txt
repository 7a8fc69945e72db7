# The speech benchmark (bench/speech/run.sh drives it): WER, real-time factor and memory.
if(NLBTC_HAVE_POCKETSPHINX)
  add_executable(speech_bench speech_bench.cpp)
  target_link_libraries(speech_bench PRIVATE nlbtc_speech nlbtc_speech_command nlbtc_speech_model nlbtc_warnings)
endif()
