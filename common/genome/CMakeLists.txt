# Gene layout derived from the model, bounds and the open-loop controller.
add_library(strider_genome genome_layout.cpp controller.cpp genome_file.cpp)
target_link_libraries(strider_genome PUBLIC strider_core strider_objective Eigen3::Eigen)
