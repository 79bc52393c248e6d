add_library(strider_path muscle_path.cpp)
target_link_libraries(strider_path PUBLIC Eigen3::Eigen strider_core)
