# The structural checker and mock ticker stand in for BehaviorTree.CPP, which
# Debian does not package; golden and seed tests use it too.
add_library(nlbtc_btcpp_rules STATIC btcpp_rules.cpp)
target_include_directories(nlbtc_btcpp_rules PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbtc_btcpp_rules PUBLIC nlbtc_schema PRIVATE tinyxml2::tinyxml2 nlbtc_warnings)

nlbtc_add_test(codegen_test SOURCES codegen_test.cpp rules_test.cpp LIBS nlbtc_codegen nlbtc_btcpp_rules)

# Tests that start from LF text need the parser.
nlbtc_add_test(codegen_seed_test SOURCES seed_test.cpp
               LIBS nlbtc_grammar nlbtc_sema nlbtc_codegen nlbtc_btcpp_rules)
nlbtc_add_test(codegen_robustness_test SOURCES robustness_test.cpp
               LIBS nlbtc_grammar nlbtc_sema nlbtc_codegen nlbtc_btcpp_rules)
nlbtc_add_test(golden_test SOURCES golden_test.cpp
               LIBS nlbtc_grammar nlbtc_sema nlbtc_codegen nlbtc_btcpp_rules)
nlbtc_add_test(control_nodes_test SOURCES control_nodes_test.cpp
               LIBS nlbtc_grammar nlbtc_sema nlbtc_codegen nlbtc_btcpp_rules)
