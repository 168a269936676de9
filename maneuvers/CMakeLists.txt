add_library(manta_maneuvers
  src/stability.cpp
  src/sensitivity.cpp
  src/uncertainty.cpp
  src/maneuvers.cpp
  src/report.cpp
  src/trial.cpp
  src/identification.cpp)
target_include_directories(manta_maneuvers PUBLIC include)
target_link_libraries(manta_maneuvers PUBLIC manta_eom PRIVATE fmt::fmt nlohmann_json::nlohmann_json Ceres::ceres)
