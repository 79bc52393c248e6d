# Libraries in dependency order (tests/layering/layers.txt): each links only
# the ones above it.
foreach(dir core flags objective muscle path model genome sim builder protocol)
  add_subdirectory(${dir})
endforeach()
