add_library(nlbtc_io io.cpp)
target_include_directories(nlbtc_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_io PRIVATE nlbtc_warnings)
