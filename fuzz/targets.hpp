// The fuzzed readers, one function per libFuzzer target (fuzz/*_fuzzer.cpp). The same functions
// run every committed input of fuzz/corpus/ in the ordinary test suite (tests/fuzz_corpus), so an
// input once found to crash stays a regression test without clang.
//
// The contract: for any input a reader returns a value or throws manta::InputError (the error
// that names the file, the key and the fault); the OpenFOAM force reader, whose documented error
// is std::runtime_error naming the folder, may throw that. Any other exception escapes and
// libFuzzer reports it as a crash, like a sanitizer finding, a leak, a hang or an out-of-memory.
#pragma once

#include <string_view>

namespace manta::fuzz {

void coefficientSet(std::string_view input);  ///< JSON coefficient set, parsed, validated, written back
void vehicleFile(std::string_view input);     ///< TOML vehicle file, parsed and validated
void captiveMatrix(std::string_view input);   ///< TOML captive-test matrix
/// TOML maneuver case; its coefficient_set "set.json" resolves to the file named by the
/// environment variable MANTA_FUZZ_SET (copied into the scratch folder on the first call).
void maneuverCase(std::string_view input);
void captiveCsv(std::string_view input);  ///< captive CSV (manta fit's input)
/// Trial CSV (manta identify's input), parsed, written back and read again, cut at its gaps.
void trialCsv(std::string_view input);
/// OpenFOAM force history: the first byte picks the layout (even: the Foundation's forces.dat;
/// odd: v1912's force.dat and moment.dat, the rest split at the first form feed), then the
/// convergence judgement on what was read.
void foamForces(std::string_view input);

/// The target of a name (coefficient_set, vehicle_file, captive_matrix, case, captive_csv,
/// foam_forces, trial_csv), or nullptr.
using Target = void (*)(std::string_view);
Target target(std::string_view name);

}  // namespace manta::fuzz
