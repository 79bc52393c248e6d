# Optimisers behind the ask/tell interface (no I/O, no threads).
add_library(strider_opt
  params_text.cpp ga_params.cpp ga_operators.cpp genetic_algorithm.cpp
  cmaes_params.cpp cmaes.cpp optimizer.cpp optimizer_factory.cpp optimizer_state.cpp)
target_link_libraries(strider_opt PUBLIC strider_core strider_objective Eigen3::Eigen)
