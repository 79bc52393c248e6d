# The `strider` executable: main + one cmd_*.cpp per subcommand (each
# registers itself). Libraries a command needs are listed here.
file(GLOB STRIDER_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(strider main.cpp command_registry.cpp ${STRIDER_CLI_COMMANDS})
target_link_libraries(strider PRIVATE strider_core strider_model strider_genome strider_sim strider_builder strider_store
                      strider_opt strider_campaign strider_flags nlohmann_json::nlohmann_json)
install(TARGETS strider RUNTIME DESTINATION bin)
# `strider local` and the tests find the bundled models here when run from
# the build tree; an installed strider looks in ../share/strider/models.
target_compile_definitions(strider PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           STRIDER_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION share/strider/models
        FILES_MATCHING PATTERN "*.xml" PATTERN "*.genome" PATTERN "*.md")
# `strider report` draws its figures with this script (../share/strider/scripts when installed).
install(FILES ${PROJECT_SOURCE_DIR}/scripts/report_figures.py DESTINATION share/strider/scripts)
