# nlbtc_nn: the seq2seq model, its trainer, decoder and model file.
#
# The default build runs on any CPU of its architecture (x86-64 baseline, any
# aarch64): the products that dominate decoding pick an AVX2/FMA or AVX-512
# kernel at run time (packed_matrix.hpp), and decoding gives the same bits on
# every kernel and architecture (exact_math.hpp). Every target that
# instantiates Eigen code of ours (the library, its tests and benches) uses the
# same flags, hence an interface target.
add_library(nlbtc_nn_arch INTERFACE)
# Contracting a * b + c into one fused multiply-add wherever the target has
# FMA (GCC does by default, even in ISO mode) would make the same source round
# differently on x86-64 and aarch64: only explicit std::fma / FMA kernels fuse.
target_compile_options(nlbtc_nn_arch INTERFACE "$<BUILD_INTERFACE:-ffp-contract=off>")
# Training runs Eigen's own GEMMs, which are faster when compiled for a newer
# CPU (x86-64-v3 about triples them). Such a build runs only on that CPU
# family; decoding still gives the same bits. Empty: the portable default.
set(NLBTC_NN_MARCH "" CACHE STRING "-march for the neural network code, e.g. x86-64-v3 (empty: runs anywhere)")
if(NLBTC_NN_MARCH)
  target_compile_options(nlbtc_nn_arch INTERFACE "$<BUILD_INTERFACE:-march=${NLBTC_NN_MARCH}>")
endif()
# The AVX2 and AVX-512 kernels are compiled whatever the build targets and
# picked at run time when the CPU has them; they give bit-identical results,
# so these switches only change speed (and let a benchmark compare kernels).
option(NLBTC_NN_AVX2 "Use the AVX2/FMA product kernel on CPUs that have it" ON)
option(NLBTC_NN_AVX512 "Use the AVX-512 product kernel on CPUs that have it" ON)
if(NOT NLBTC_NN_AVX2)
  target_compile_definitions(nlbtc_nn_arch INTERFACE NLBTC_NN_NO_AVX2=1)
endif()
if(NOT NLBTC_NN_AVX512)
  target_compile_definitions(nlbtc_nn_arch INTERFACE NLBTC_NN_NO_AVX512=1)
endif()
# Header-only, used only while building: not a dependency of the installed package.
target_link_libraries(nlbtc_nn_arch INTERFACE "$<BUILD_INTERFACE:Eigen3::Eigen>")

add_library(nlbtc_nn model.cpp model_file.cpp output_grammar.cpp rare_words.cpp recombine.cpp train.cpp
            word_map.cpp)
target_include_directories(nlbtc_nn PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_nn PRIVATE nlbtc_nn_arch nlbtc_warnings nlbtc_io nlbtc_lf_tokens ZLIB::ZLIB Threads::Threads)
