# manta_pipeline: the pipeline as library calls, above every stage (cfd and maneuvers): campaigns
# (which stored runs a computation may reuse), assembling a set from fits, maneuver cases, the
# whole pipeline (run) and the report orchestration. The CLI and the Python module sit on it.
add_library(manta_pipeline
  src/campaign.cpp
  src/assemble.cpp
  src/maneuver_case.cpp
  src/run.cpp
  src/report.cpp
  src/vehicle_properties.cpp
  src/uncertainty.cpp
  src/propagation.cpp
  src/design.cpp
  src/identify.cpp)
target_include_directories(manta_pipeline PUBLIC include)
target_link_libraries(manta_pipeline PUBLIC manta_cfd manta_maneuvers PRIVATE fmt::fmt nlohmann_json::nlohmann_json
  PkgConfig::TOMLPP Ceres::ceres)
# The report renderer (report/render.py, matplotlib), run from the source tree.
target_compile_definitions(manta_pipeline PRIVATE MANTA_REPORT_RENDERER="${PROJECT_SOURCE_DIR}/report/render.py")
# The design plots (report/design_plots.py, matplotlib), run from the source tree.
target_compile_definitions(manta_pipeline PRIVATE MANTA_DESIGN_PLOTTER="${PROJECT_SOURCE_DIR}/report/design_plots.py")
# The identification plots (report/identify_plots.py, matplotlib), run from the source tree.
target_compile_definitions(manta_pipeline PRIVATE MANTA_IDENTIFY_PLOTTER="${PROJECT_SOURCE_DIR}/report/identify_plots.py")
