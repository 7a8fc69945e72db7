# A program that embeds nlbtc through its installed CMake package:
#
#   cmake --install build --prefix /opt/nlbtc
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/opt/nlbtc
#   cmake --build build-embed && build-embed/embed
#
# .ci/run does exactly this against a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(nlbtc_embed_example LANGUAGES CXX)

find_package(nlbtc 0.1 REQUIRED)

add_executable(embed main.cpp)
target_compile_features(embed PRIVATE cxx_std_20)
target_link_libraries(embed PRIVATE nlbtc::nlbtc)
