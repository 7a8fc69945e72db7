# The server through real HTTP on ephemeral loopback ports (cpp-httplib's
# client). serve_cli_test runs build/nlbtc serve, so nlbtc is built first;
# server_test is the server in process (CI also runs it under ThreadSanitizer).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_CLIENT REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
find_package(nlohmann_json 3.10 REQUIRED)
nlbtc_add_test(server_test SOURCES server_test.cpp
  LIBS nlbtc_server nlbtc_compiler PkgConfig::HTTPLIB_CLIENT nlohmann_json::nlohmann_json Threads::Threads)
nlbtc_add_test(serve_cli_test SOURCES serve_cli_test.cpp
  LIBS PkgConfig::HTTPLIB_CLIENT nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(serve_cli_test nlbtc)
# POST /api/transcribe: hears real audio when PocketSphinx is built (espeak-ng and sox make it at test time).
nlbtc_add_test(transcribe_test SOURCES transcribe_test.cpp
  LIBS nlbtc_server nlbtc_speech nlbtc_speech_command nlbtc_io PkgConfig::HTTPLIB_CLIENT nlohmann_json::nlohmann_json Threads::Threads)
find_program(TRANSCRIBE_ESPEAK_NG espeak-ng)
find_program(TRANSCRIBE_SOX sox)
target_compile_definitions(transcribe_test PRIVATE ESPEAK_NG="${TRANSCRIBE_ESPEAK_NG}" SOX="${TRANSCRIBE_SOX}"
                           NLBTC_EXPECT_POCKETSPHINX=$<BOOL:${NLBTC_HAVE_POCKETSPHINX}>)
