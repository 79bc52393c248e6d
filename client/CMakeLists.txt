# Simulator client (issue 4).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/client.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/client.cmake)
endif()
