# manta_common: what every module shares (units and angle conversions). Header-only, at the
# bottom of the dependency graph.
add_library(manta_common INTERFACE)
target_include_directories(manta_common INTERFACE include)
