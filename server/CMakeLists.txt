# GA server: optimisers, SQLite store, lease scheduler, executable.
foreach(dir opt store sched)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server_main.cpp)
  include(${CMAKE_CURRENT_SOURCE_DIR}/server.cmake OPTIONAL)
endif()
