# nlbtc_nn: the seq2seq model, its trainer, decoder and model file.
#
# Eigen is header-only, so its kernels are compiled with whatever flags our
# targets use. AVX2 + FMA roughly triples GEMM throughput over the x86-64
# baseline; every target that instantiates Eigen code of ours (the library,
# its tests and benches) must use the same flags, hence an interface target.
option(NLBTC_NN_AVX2 "Compile the neural network code for x86-64-v3 (AVX2, FMA)" ON)
add_library(nlbtc_nn_arch INTERFACE)
if(NLBTC_NN_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(nlbtc_nn_arch INTERFACE -march=x86-64-v3)
endif()
# The few-vector products used in decoding (and the trainer's recurrent
# products) also have an AVX-512 kernel, picked at run time when the CPU has
# it; it gives bit-identical results, so this switch only changes speed.
option(NLBTC_NN_AVX512 "Use the AVX-512 product kernel on CPUs that have it" ON)
if(NOT NLBTC_NN_AVX512)
  target_compile_definitions(nlbtc_nn_arch INTERFACE NLBTC_NN_NO_AVX512=1)
endif()
target_link_libraries(nlbtc_nn_arch INTERFACE Eigen3::Eigen)

add_library(nlbtc_nn model.cpp model_file.cpp train.cpp)
target_include_directories(nlbtc_nn PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_nn PRIVATE nlbtc_nn_arch nlbtc_warnings nlbtc_io ZLIB::ZLIB Threads::Threads)
