# Optimisers behind the ask/tell interface (no I/O, no threads).
add_library(strider_opt
  ga_params.cpp byte_codec.cpp ga_operators.cpp genetic_algorithm.cpp optimizer.cpp synthetic_objective.cpp)
target_link_libraries(strider_opt PUBLIC strider_core)
