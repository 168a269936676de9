# manta_cfd: vehicle geometry (surface meshes, STL, hydrostatics) and, with issues 4 and 6,
# the virtual captive tests. It heads the pipeline and links manta_coefficients to hand
# its results on.
add_library(manta_cfd
  src/geometry.cpp
  src/mesh.cpp
  src/vehicle_file.cpp
  src/panel_method.cpp
  src/viscous.cpp
  src/captive.cpp
  src/openfoam.cpp)
target_include_directories(manta_cfd PUBLIC include)
target_link_libraries(manta_cfd PUBLIC manta_coefficients Eigen3::Eigen PRIVATE PkgConfig::TOMLPP fmt::fmt OpenMP::OpenMP_CXX
  ${MANTA_OPENBLAS_LIB})
