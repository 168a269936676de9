# The Python module `manta` (pybind11 on manta_pipeline): built into <build>/python/manta, which
# scripts/setup.sh puts on Debian's python3 path. Debian's interpreter is used (/usr/bin/python3,
# with numpy and matplotlib), not whatever python3 comes first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(_manta NO_EXTRAS src/bindings.cpp src/sets.cpp src/geometry.cpp src/captive.cpp src/fits.cpp
  src/maneuvers.cpp src/pipeline.cpp)
target_link_libraries(_manta PRIVATE manta_pipeline)
set(MANTA_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(_manta PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MANTA_PYTHON_DIR}/manta)
# The package's Python files next to the extension, refreshed on every build.
add_custom_command(TARGET _manta POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/manta/__init__.py
          ${MANTA_PYTHON_DIR}/manta/__init__.py)
set(MANTA_PYTHON_DIR ${MANTA_PYTHON_DIR} PARENT_SCOPE)
set(MANTA_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
