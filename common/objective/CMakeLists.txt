# Gene bounds and synthetic test objectives over the 61-gene layout: shared by
# the optimiser (server) and the evaluating clients.
add_library(strider_objective synthetic_objective.cpp)
target_link_libraries(strider_objective PUBLIC strider_core)
