# A load generator for `nlbtc serve` (not a Google Benchmark: it reports
# throughput and latency percentiles of concurrent HTTP clients).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB_BENCH REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
find_package(nlohmann_json 3.10 REQUIRED)
add_executable(server_load server_load.cpp)
target_link_libraries(server_load PRIVATE nlbtc_server nlbtc_compiler PkgConfig::HTTPLIB_BENCH
  nlohmann_json::nlohmann_json Threads::Threads nlbtc_warnings)
target_compile_definitions(server_load PRIVATE NLBTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
