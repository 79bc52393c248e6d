strider_test(test_opt ga_params_test.cpp ga_operators_test.cpp genetic_algorithm_test.cpp synthetic_objective_test.cpp
             cmaes_params_test.cpp cmaes_test.cpp optimizer_factory_test.cpp)
target_link_libraries(test_opt PRIVATE strider_opt)
