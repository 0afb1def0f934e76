# gnnav_serve: the JSON-lines protocol of `gnnav serve` (serve_protocol.h), with the home's
# memory (serve_memory.h) and the searcher's session (serve_searcher.h) it keeps between
# requests. Input: one request per line; output: one reply per line. A library of its own, on the
# runtime alone, so the command, its fuzz target and the soak test drive the same code and the
# robot's program links no simulator.
gnnav_library(gnnav_serve serve STATIC src/serve_protocol.cpp src/serve_memory.cpp src/serve_searcher.cpp
  src/prior_query.cpp)
target_link_libraries(gnnav_serve PUBLIC gnnav::runtime_core gnnav::runtime_labels gnnav::runtime_maps
  gnnav::runtime_search gnnav::models gnnav::common)
target_compile_options(gnnav_serve PRIVATE ${GNNAV_FUZZ_COVERAGE_FLAGS})  # a fuzz target reads it
