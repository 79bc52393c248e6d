# Libraries in dependency order: each layer links only the ones above it.
foreach(dir core objective muscle path model genome sim builder protocol)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
