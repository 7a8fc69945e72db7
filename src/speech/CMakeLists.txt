# Speech input (issue 13), two libraries:
#   nlbtc_speech_model  the domain language model and its pronunciations (include/nlbtc/speech_model.hpp);
#                       plain C++, always built
#   nlbtc_speech        WAV decoding and the PocketSphinx recognizer (include/nlbtc/speech.hpp). PocketSphinx
#                       is optional (Debian: libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us): without
#                       it the library still builds and Recognizer::load says what to install.
add_library(nlbtc_speech_model language_model.cpp numbers.cpp pronounce.cpp training_text.cpp)
target_include_directories(nlbtc_speech_model PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_speech_model PUBLIC nlbtc_dataset nlbtc_schema nlbtc_diagnostics PRIVATE nlbtc_warnings)

option(NLBTC_SPEECH "Recognize speech (nlbtc listen) when PocketSphinx is installed" ON)
find_package(PkgConfig REQUIRED)
if(NLBTC_SPEECH)
  pkg_check_modules(POCKETSPHINX pocketsphinx sphinxbase)
else()
  set(POCKETSPHINX_FOUND FALSE)
endif()
if(POCKETSPHINX_FOUND)
  message(STATUS "PocketSphinx ${POCKETSPHINX_pocketsphinx_VERSION}: nlbtc listen recognizes speech")
  add_library(nlbtc_speech wav.cpp speech.cpp recognizer.cpp cepstral_spread.cpp)
  # Debian 12's sphinxbase.pc names /usr/include/sphinxbase, which the package does not ship (its headers are
  # under the multiarch directory), and CMake refuses an imported target with a missing path: keep the ones
  # that exist.
  set(pocketsphinx_includes "")
  foreach(dir ${POCKETSPHINX_INCLUDE_DIRS})
    if(IS_DIRECTORY "${dir}")
      list(APPEND pocketsphinx_includes "${dir}")
    endif()
  endforeach()
  target_include_directories(nlbtc_speech SYSTEM PRIVATE ${pocketsphinx_includes})
  target_link_libraries(nlbtc_speech PRIVATE ${POCKETSPHINX_LINK_LIBRARIES})
else()
  message(STATUS "PocketSphinx not found: nlbtc listen will say it was built without speech recognition")
  add_library(nlbtc_speech wav.cpp speech.cpp no_recognizer.cpp cepstral_spread.cpp)
endif()
set(NLBTC_HAVE_POCKETSPHINX "${POCKETSPHINX_FOUND}" CACHE INTERNAL "whether PocketSphinx was found (tests/speech)")
target_include_directories(nlbtc_speech PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_speech PRIVATE nlbtc_speech_model nlbtc_warnings)

# nlbtc_speech_command: the recognizer's N best hypotheses judged by the compiler (include/nlbtc/speech_command.hpp),
# above both so that neither depends on the other; `nlbtc listen` and the server call it.
add_library(nlbtc_speech_command speech_command.cpp)
target_include_directories(nlbtc_speech_command PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_speech_command PUBLIC nlbtc_speech nlbtc_compiler PRIVATE nlbtc_warnings)

# nlbtc_microphone: recording a command from ALSA for `nlbtc listen --mic` (include/nlbtc/microphone.hpp).
# ALSA is optional (Debian: libasound2-dev): without it --mic says what to install. A cross build finds the
# target's alsa.pc only if libasound2-dev:arm64 is installed, which CI does not do.
option(NLBTC_MICROPHONE "Record from the microphone (nlbtc listen --mic) when ALSA is installed" ON)
if(NLBTC_MICROPHONE)
  pkg_check_modules(ALSA IMPORTED_TARGET alsa)
else()
  set(ALSA_FOUND FALSE)
endif()
if(ALSA_FOUND)
  message(STATUS "ALSA ${ALSA_VERSION}: nlbtc listen --mic records from the microphone")
  add_library(nlbtc_microphone recording.cpp microphone_alsa.cpp)
  target_link_libraries(nlbtc_microphone PRIVATE PkgConfig::ALSA)
else()
  message(STATUS "ALSA not found: nlbtc listen --mic will say it was built without it")
  add_library(nlbtc_microphone recording.cpp no_microphone.cpp)
endif()
set(NLBTC_HAVE_ALSA "${ALSA_FOUND}" CACHE INTERNAL "whether ALSA was found (tests/speech)")
target_include_directories(nlbtc_microphone PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_microphone PUBLIC nlbtc_speech PRIVATE nlbtc_warnings)
