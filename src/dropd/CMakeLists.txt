# Layers, lower never includes higher:
#   core -> io -> perception -> frontend -> slam -> eval / sim -> app
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(perception)
add_subdirectory(frontend)
add_subdirectory(slam)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(app)
