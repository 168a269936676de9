add_library(manta_coefficients
  src/terms.cpp
  src/coefficient_set.cpp
  src/conversions.cpp
  src/fit.cpp
  src/captive_run.cpp
  src/extraction.cpp
  src/database.cpp)
target_include_directories(manta_coefficients PUBLIC include)
# toml++ is public: toml_table.hpp (strict TOML input) is used by cfd and the CLI.
# Eigen is public (fit.hpp); Ceres (with SuiteSparse) is an implementation detail of the fits.
target_link_libraries(manta_coefficients PUBLIC manta_common PkgConfig::TOMLPP Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json fmt::fmt
  Ceres::ceres PkgConfig::SQLITE3)
