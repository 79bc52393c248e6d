# strider_builder: species input (models/species/*.xml) -> model XML text.
add_library(strider_builder
  species_input.cpp
  cone_inertia.cpp
  leg_pose.cpp
  muscle_placement.cpp
  number_text.cpp
  model_builder.cpp)
target_link_libraries(strider_builder PUBLIC strider_core Eigen3::Eigen PRIVATE pugixml::pugixml)
