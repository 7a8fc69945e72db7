# nlbtc_resources: where the shipped schema and model are (include/nlbtc/resources.hpp).
add_library(nlbtc_resources resources.cpp)
target_include_directories(nlbtc_resources PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_resources PRIVATE nlbtc_warnings)

# The build-tree marker: executables below the build tree read the data of this
# source tree; an installed or copied executable has no marker above it.
file(WRITE "${PROJECT_BINARY_DIR}/nlbtc-build-tree.txt"
  "${PROJECT_SOURCE_DIR}\n"
  "Written by CMake: nlbtc executables in this build tree read model/ and data/schema/ of the source tree above.\n")
