add_executable(manta main.cpp case_file.cpp)
target_link_libraries(manta PRIVATE manta_maneuvers manta_cfd CLI11::CLI11 PkgConfig::TOMLPP fmt::fmt nlohmann_json::nlohmann_json)
# The report renderer (report/render.py, matplotlib), run from the source tree.
target_compile_definitions(manta PRIVATE MANTA_REPORT_RENDERER="${PROJECT_SOURCE_DIR}/report/render.py")
