# gnnav::runtime_search: the searcher the robot runs (searcher.h): the detector profile, the
# robot's map of where things lie and what sees them, the verification of sightings and the
# priors over areas. On the runtime core (the model, the session) and gnnav::runtime_planning
# (the grid, A*, what the camera sees) only, so every robot program can link it.
# (The parent adds this directory with add_subdirectory(search).)
gnnav_library(gnnav_runtime_search runtime_search
  src/area_prior.cpp
  src/detector_profile.cpp
  src/room_prior.cpp
  src/search_map.cpp
  src/searcher.cpp
  src/searcher_setup.cpp
  src/sighting_tracker.cpp)
target_link_libraries(gnnav_runtime_search PUBLIC gnnav::runtime_core gnnav::runtime_planning)
