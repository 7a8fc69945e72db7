add_library(nlbtc_sema sema.cpp)
target_include_directories(nlbtc_sema PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_sema PUBLIC nlbtc_schema nlbtc_diagnostics nlbtc_lf_tokens PRIVATE nlbtc_warnings)
