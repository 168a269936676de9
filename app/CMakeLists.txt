# The command line: one file per command group on manta_pipeline.
add_executable(manta main.cpp console.cpp maneuver_commands.cpp coefficient_commands.cpp geometry_command.cpp
  captive_command.cpp pipeline_commands.cpp db_command.cpp identify_command.cpp)
target_link_libraries(manta PRIVATE manta_pipeline CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
