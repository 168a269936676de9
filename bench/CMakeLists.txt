add_executable(manta_bench turning_circle_bench.cpp)
target_link_libraries(manta_bench PRIVATE manta_maneuvers benchmark::benchmark)
target_compile_definitions(manta_bench PRIVATE MANTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Geometry and panel-method speed (issues 3 and 4).
add_executable(manta_geometry_bench geometry_bench.cpp)
target_link_libraries(manta_geometry_bench PRIVATE manta_cfd benchmark::benchmark)

# Panel-count convergence of the AFF-8 seed matrix (prints the doubling table of docs/panel_method.md).
add_executable(manta_panel_convergence panel_convergence.cpp)
target_link_libraries(manta_panel_convergence PRIVATE manta_cfd)

# Potential-flow loads at high panel counts (the junction check of docs/panel_method.md).
add_executable(manta_high_resolution high_resolution.cpp)
target_link_libraries(manta_high_resolution PRIVATE manta_cfd)

# The C++ half of bench/python_overhead.py (a loop of turning circles).
add_executable(manta_turn_loop turn_loop.cpp)
target_link_libraries(manta_turn_loop PRIVATE manta_maneuvers)

# One design evaluation on a new geometry (issue 19: at most 10 s on 2 cores).
add_executable(manta_design_bench design_bench.cpp)
target_link_libraries(manta_design_bench PRIVATE manta_pipeline benchmark::benchmark)
target_compile_definitions(manta_design_bench PRIVATE MANTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# System identification from trials (issue 20: 12 coefficients from 600 s at 10 Hz in at most 30 s).
add_executable(manta_identify_bench identify_bench.cpp)
target_link_libraries(manta_identify_bench PRIVATE manta_maneuvers benchmark::benchmark)
target_compile_definitions(manta_identify_bench PRIVATE MANTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
