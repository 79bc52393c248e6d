# Layering (layers.txt): the sources follow it, and the checker catches each
# kind of violation in the fixture tree violations/ (and nothing else there).
add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES TIMEOUT 60)
add_test(NAME layering_catches_violations
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_violations.sh ${CMAKE_CURRENT_SOURCE_DIR}/violations)
set_tests_properties(layering_catches_violations PROPERTIES TIMEOUT 60)
