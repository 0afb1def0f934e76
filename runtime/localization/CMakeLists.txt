# gnnav_runtime_localization: the optional localisation component of the runtime (RGB-D
# back-projection and robust multi-view fusion). It is the only runtime part that needs Ceres,
# so robots without it link gnnav::runtime_core alone. Ceres is PRIVATE: the public header uses
# Eigen only.
gnnav_library(gnnav_runtime_localization runtime_localization src/localization.cpp)
target_link_libraries(gnnav_runtime_localization PUBLIC gnnav::runtime_core)
gnnav_link_ceres(gnnav_runtime_localization)  # cmake/GnnavCeres.cmake: the shared library, and why
