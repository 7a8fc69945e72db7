# The CLI is thin: it parses flags (CLI11) and hands them to the stage
# libraries. Every subcommand is in nlbtc_cli so tests can run one in process;
# the executable is main.cpp alone.
# The interactive prompt edits lines and keeps history with libedit (Debian: libedit-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)

add_library(nlbtc_cli STATIC
  options.cpp compile.cpp prompt.cpp check.cpp score.cpp train_eval.cpp gen_command.cpp serve.cpp listen.cpp listen_mic.cpp run.cpp)
target_include_directories(nlbtc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nlbtc_cli
  PUBLIC nlbtc_compiler CLI11::CLI11
  PRIVATE nlbtc_eval nlbtc_frontend nlbtc_nn nlbtc_text nlbtc_grammar nlbtc_schema nlbtc_sema nlbtc_codegen nlbtc_dataset
          nlbtc_gen nlbtc_speech nlbtc_speech_command nlbtc_microphone nlbtc_speech_model nlbtc_io nlbtc_resources nlbtc_diagnostics nlbtc_server PkgConfig::LIBEDIT nlbtc_warnings)

# `nlbtc run` needs BehaviorTree.CPP; without it the subcommand explains that.
if(NLBTC_HAVE_BTCPP)
  target_link_libraries(nlbtc_cli PRIVATE nlbtc_run)
  target_compile_definitions(nlbtc_cli PRIVATE NLBTC_HAVE_BTCPP)
endif()

add_executable(nlbtc main.cpp)
target_link_libraries(nlbtc PRIVATE nlbtc_cli nlbtc_warnings)
# Put the binary at the top of the build tree so README commands stay short.
set_target_properties(nlbtc PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
# An installed nlbtc must still find a BehaviorTree.CPP outside the system paths (/opt/..., a ROS prefix).
if(NLBTC_HAVE_BTCPP)
  set_target_properties(nlbtc PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
endif()
