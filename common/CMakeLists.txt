# manta_common: what every module shares, at the bottom of the dependency graph: the input
# error ("FILE: KEY: reason"), units and angle conversions, atomic file writes, the strict TOML
# and JSON readers, enum names, and the message handler for progress and warnings.
add_library(manta_common src/input_error.cpp src/files.cpp src/process.cpp src/names.cpp src/json_table.cpp)
target_include_directories(manta_common PUBLIC include)
target_link_libraries(manta_common PUBLIC PkgConfig::TOMLPP nlohmann_json::nlohmann_json)
