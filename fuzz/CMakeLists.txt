# The fuzzed readers (targets.hpp), built always: the test suite runs the committed corpus
# through them (tests/fuzz_corpus_test.cpp).
add_library(manta_fuzz_targets STATIC targets.cpp)
target_include_directories(manta_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(manta_fuzz_targets PUBLIC manta_pipeline)

# libFuzzer executables, one per reader (clang only: -DMANTA_FUZZ=ON with
# CMAKE_CXX_COMPILER=clang++; scripts/fuzz.sh builds and runs them). Everything is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt), the targets linked with
# libFuzzer's main.
if(MANTA_FUZZ)
  set(MANTA_FUZZERS coefficient_set vehicle_file captive_matrix case captive_csv foam_forces trial_csv)
  add_custom_target(fuzzers)
  foreach(name ${MANTA_FUZZERS})
    add_executable(${name}_fuzzer fuzzer.cpp)
    target_compile_definitions(${name}_fuzzer PRIVATE MANTA_FUZZ_TARGET=${name})
    target_link_libraries(${name}_fuzzer PRIVATE manta_fuzz_targets)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${name}_fuzzer)
  endforeach()
endif()
