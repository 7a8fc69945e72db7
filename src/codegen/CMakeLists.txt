add_library(nlbtc_codegen xml.cpp text.cpp dot.cpp readback.cpp)
target_include_directories(nlbtc_codegen PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_codegen PUBLIC nlbtc_schema nlbtc_lf_tokens PRIVATE tinyxml2::tinyxml2 nlbtc_warnings)
