strider_test(test_model model_loader_test.cpp model_errors_test.cpp model_variant_test.cpp joint_spin_test.cpp
             start_state_test.cpp plausibility_test.cpp)
target_compile_definitions(test_model PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_model PRIVATE strider_model)
# fuzz_model_loader is declared in common/model/CMakeLists.txt (fuzz builds
# configure without tests/).
