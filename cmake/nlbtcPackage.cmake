# `cmake --install` and the package another CMake project finds:
#
#   find_package(nlbtc 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE nlbtc::nlbtc)
#
# Installs the nlbtc executable, the libraries in NLBTC_EXPORTED_LIBRARIES
# (each as nlbtc::<name>, and nlbtc::nlbtc linking them all), the public headers
# (include/nlbtc), the data the libraries read at run time (share/nlbtc) and
# lib/cmake/nlbtc/{nlbtcConfig,nlbtcConfigVersion,nlbtcTargets}.cmake.
include(CMakePackageConfigHelpers)

set(NLBTC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/nlbtc")
# The data directory relative to the prefix: the resource lookup finds it as
# <executable>/../${NLBTC_INSTALL_DATADIR} (src/resources).
set(NLBTC_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/nlbtc")

# Stage libraries name include/ of the source tree as a PUBLIC include
# directory; installed, the headers are in <prefix>/include (INCLUDES
# DESTINATION below), so the source path is a build-tree-only requirement.
foreach(library IN LISTS NLBTC_EXPORTED_LIBRARIES)
  get_target_property(directories ${library} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT directories)
    continue()
  endif()
  set(rewritten)
  foreach(directory IN LISTS directories)
    if(directory STREQUAL "${PROJECT_SOURCE_DIR}/include")
      list(APPEND rewritten "$<BUILD_INTERFACE:${directory}>")
    else()
      list(APPEND rewritten "${directory}")
    endif()
  endforeach()
  set_target_properties(${library} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${rewritten}")
endforeach()

# nlbtc::nlbtc: one name for everything (the target `nlbtc` is the executable).
add_library(nlbtc_package INTERFACE)
set_target_properties(nlbtc_package PROPERTIES EXPORT_NAME nlbtc)
target_link_libraries(nlbtc_package INTERFACE ${NLBTC_EXPORTED_LIBRARIES})
add_library(nlbtc::nlbtc ALIAS nlbtc_package)

install(TARGETS ${NLBTC_EXPORTED_LIBRARIES} ${NLBTC_EXPORTED_HELPERS} nlbtc_package
  EXPORT nlbtcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS nlbtc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The headers of the exported libraries only: the server, speech and dry-run
# libraries are the CLI's (they would drag cpp-httplib, PocketSphinx and
# BehaviorTree.CPP into every consumer), so their headers stay out too.
install(DIRECTORY include/nlbtc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp"
        PATTERN "server.hpp" EXCLUDE PATTERN "speech.hpp" EXCLUDE PATTERN "speech_model.hpp" EXCLUDE
        PATTERN "run.hpp" EXCLUDE)
install(EXPORT nlbtcTargets NAMESPACE nlbtc:: DESTINATION ${NLBTC_INSTALL_CMAKEDIR})

# What the libraries and the executable read at run time.
install(FILES data/schema/robot.xml DESTINATION ${NLBTC_INSTALL_DATADIR}/schema)
install(FILES model/robot.nlbtc DESTINATION ${NLBTC_INSTALL_DATADIR}/model)
# The speech model beside it (nlbtc listen, nlbtc speech-model), and the acoustic
# model's means adapted to the robot's commands (bench/speech/adapt.sh).
install(FILES model/robot.lm model/robot.dic model/robot.means DESTINATION ${NLBTC_INSTALL_DATADIR}/model)

configure_package_config_file(cmake/nlbtcConfig.cmake.in "${PROJECT_BINARY_DIR}/nlbtcConfig.cmake"
  INSTALL_DESTINATION ${NLBTC_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API, so only the same minor is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/nlbtcConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/nlbtcConfig.cmake" "${PROJECT_BINARY_DIR}/nlbtcConfigVersion.cmake"
  DESTINATION ${NLBTC_INSTALL_CMAKEDIR})
