# The command-line parser every executable uses (CLI11, header-only: compiled here once).
add_library(strider_flags flag_parser.cpp)
target_link_libraries(strider_flags PUBLIC strider_core PRIVATE CLI11::CLI11)
