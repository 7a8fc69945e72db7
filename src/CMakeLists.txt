# One library per pipeline stage; each folder owns its CMakeLists.txt.
# Order follows the dependencies between stages.
foreach(stage diagnostics io grammar schema sema codegen dataset gen text nn frontend eval cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt")
    add_subdirectory(${stage})
  endif()
endforeach()
