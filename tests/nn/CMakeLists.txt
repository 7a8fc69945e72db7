nlbtc_add_test(nn_gradient_test SOURCES gradient_test.cpp LIBS nlbtc_nn nlbtc_nn_arch)
target_include_directories(nn_gradient_test PRIVATE ${PROJECT_SOURCE_DIR}/src/nn)
nlbtc_add_test(nn_model_test SOURCES model_test.cpp LIBS nlbtc_nn nlbtc_nn_arch)
target_include_directories(nn_model_test PRIVATE ${PROJECT_SOURCE_DIR}/src/nn)
