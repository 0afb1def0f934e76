# gnnav_scoring: how a link predictor is scored, shared by training (validation, calibration)
# and evaluation (zero-shot on AI2-THOR), so evaluation never links the trainer: the binary
# metrics (AUC, AP, accuracy), Platt calibration (Ceres) and the classic heuristics (Katz with
# CHOLMOD). Inputs are scores and 0/1 labels, or an edge list; outputs are numbers.
# Debian 12's SuiteSparse ships no CMake config or pkg-config file for CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
gnnav_library(gnnav_scoring scoring src/heuristics.cpp src/metrics.cpp src/platt.cpp)
# The sources that bring Ceres (and with it glog, gflags) and CHOLMOD stay units of their own,
# out of the unity build's batches: a program that links gnnav_scoring for the metrics alone
# then never pulls their objects in, and --as-needed leaves those libraries off its load list.
set_source_files_properties(src/platt.cpp src/heuristics.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(gnnav_scoring PUBLIC gnnav::models gnnav::common PRIVATE ${CHOLMOD_LIBRARY})
gnnav_link_ceres(gnnav_scoring)  # cmake/GnnavCeres.cmake
target_include_directories(gnnav_scoring SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
