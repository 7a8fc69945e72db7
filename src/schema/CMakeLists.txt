add_library(nlbtc_schema schema.cpp)
target_include_directories(nlbtc_schema PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_schema PUBLIC nlbtc_diagnostics nlbtc_lf_tokens PRIVATE tinyxml2::tinyxml2 nlbtc_warnings)
