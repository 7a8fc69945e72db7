add_library(nlbtc_dataset dataset.cpp)
target_include_directories(nlbtc_dataset PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_dataset PUBLIC nlbtc_diagnostics PRIVATE nlbtc_warnings)
