# Layers, lower never includes higher:
#   core -> io -> perception -> frontend -> slam -> eval / sim -> system -> viewer -> app
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(perception)
add_subdirectory(frontend)
add_subdirectory(slam)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(system)
add_subdirectory(viewer)  # the live viewer (docs/viewer.md), used by app
add_subdirectory(app)
if(DROPD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
