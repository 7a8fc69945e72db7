# The dry run in the real BehaviorTree.CPP (only added where find_package found it).
add_library(nlbtc_run run.cpp)
target_include_directories(nlbtc_run PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_run PUBLIC nlbtc_schema PRIVATE BT::behaviortree_cpp nlbtc_warnings)
