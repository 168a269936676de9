add_library(manta_coefficients
  src/terms.cpp
  src/coefficient_set.cpp
  src/conversions.cpp
  src/fit.cpp
  src/captive_run.cpp
  src/extraction.cpp
  src/database.cpp
  src/grid_convergence.cpp
  src/distribution.cpp)
target_include_directories(manta_coefficients PUBLIC include)
# Eigen is public (fit.hpp, captive_run.hpp); Ceres (with SuiteSparse) is an implementation detail
# of the fits, SQLite of the database.
target_link_libraries(manta_coefficients PUBLIC manta_common Eigen3::Eigen PRIVATE fmt::fmt Ceres::ceres
  PkgConfig::SQLITE3)
