add_library(nlbtc_text anonymize.cpp canonical.cpp lexer.cpp lexicon.cpp)
target_include_directories(nlbtc_text PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_text PUBLIC nlbtc_diagnostics PRIVATE nlbtc_lf_tokens nlbtc_warnings)
