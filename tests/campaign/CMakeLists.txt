strider_test(test_campaign campaign_plan_test.cpp)
target_link_libraries(test_campaign PRIVATE strider_campaign strider_model strider_genome strider_sim)
target_compile_definitions(test_campaign PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           STRIDER_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
