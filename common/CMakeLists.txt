# Libraries in dependency order: each layer links only the ones above it.
add_subdirectory(core)
add_subdirectory(muscle)
add_subdirectory(path)
add_subdirectory(model)
add_subdirectory(genome)
add_subdirectory(sim)
