# nlbtc_server: `nlbtc serve`, the web page and the JSON API over HTTP
# (include/nlbtc/server.hpp), on Debian's cpp-httplib and nlohmann-json.
# The page's files (web/) are compiled into the library by embed_assets.cmake.
find_package(PkgConfig REQUIRED)
# cpp-httplib's header must see the flags its library was built with
# (OpenSSL, zlib, brotli support change its classes), hence pkg-config.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
find_package(nlohmann_json 3.10 REQUIRED)

set(NLBTC_WEB_FILES index.html app.js tree.js speech.js recorder.js style.css)
list(TRANSFORM NLBTC_WEB_FILES PREPEND "${PROJECT_SOURCE_DIR}/web/" OUTPUT_VARIABLE web_paths)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/assets.cpp -DWEB_DIR=${PROJECT_SOURCE_DIR}/web
          "-DFILES=${NLBTC_WEB_FILES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${web_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the web page (web/) into nlbtc_server"
  VERBATIM)

add_library(nlbtc_server STATIC server.cpp api.cpp transcribe.cpp fixes.cpp tree.cpp ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp)
target_include_directories(nlbtc_server PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbtc_server
  PUBLIC nlbtc_compiler nlbtc_speech
  PRIVATE nlbtc_speech_command PkgConfig::HTTPLIB nlohmann_json::nlohmann_json tinyxml2::tinyxml2 Threads::Threads nlbtc_warnings)
