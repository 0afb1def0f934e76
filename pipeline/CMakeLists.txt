# gnnav_pipeline: the YAML config of `gnnav pipeline` (pipeline_config.h): its stages' options,
# the sweeps it expands into runs, and errors that name the file, line and key. A library of its
# own so the command and its fuzz target read configs with the same code.
find_package(yaml-cpp REQUIRED)
gnnav_library(gnnav_pipeline pipeline STATIC src/pipeline_config.cpp)
target_link_libraries(gnnav_pipeline PUBLIC gnnav::common PRIVATE yaml-cpp)
target_compile_options(gnnav_pipeline PRIVATE ${GNNAV_FUZZ_COVERAGE_FLAGS})  # a fuzz target reads it
