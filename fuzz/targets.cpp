#include "targets.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "manta/cfd/openfoam.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/coefficients/captive_run.hpp"
#include "manta/coefficients/coefficient_set.hpp"
#include "manta/common/files.hpp"
#include "manta/common/input_error.hpp"
#include "manta/maneuvers/trial.hpp"
#include "manta/pipeline/maneuver_case.hpp"

namespace manta::fuzz {

namespace fs = std::filesystem;

namespace {
// A scratch folder of this process, for the readers that take a path.
const fs::path& scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("manta-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path writeScratch(const std::string& name, std::string_view text) {
  const auto path = scratch() / name;
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(text.data(), std::streamsize(text.size()));
  return path;
}

// An InputError is the documented outcome for bad input; anything else escapes.
template <class Read>
void holdsTheContract(Read&& read) {
  try {
    read();
  } catch (const manta::InputError&) {
  }
}
}  // namespace

void coefficientSet(std::string_view input) {
  holdsTheContract([&] {
    const auto set = coefficients::parseCoefficientSet(std::string(input), "set.json");
    (void)coefficients::toJson(set);  // what was read can be written back
  });
}

void vehicleFile(std::string_view input) {
  // Relative paths (base_set, reference_set) resolve in the scratch folder.
  holdsTheContract([&] { (void)cfd::parseVehicleFile(std::string(input), scratch() / "vehicle.toml"); });
}

void captiveMatrix(std::string_view input) {
  const auto path = writeScratch("matrix.toml", input);
  holdsTheContract([&] { (void)cfd::readCaptiveMatrix(path); });
}

void maneuverCase(std::string_view input) {
  static const bool ready = [] {
    if (const char* set = std::getenv("MANTA_FUZZ_SET")) writeScratch("set.json", readTextFile(set));
    return true;
  }();
  (void)ready;
  const auto path = writeScratch("case.toml", input);
  holdsTheContract([&] { (void)pipeline::readCase(path); });
}

void captiveCsv(std::string_view input) {
  holdsTheContract([&] { (void)coefficients::parseCaptiveCsv(std::string(input), "captive.csv"); });
}

void trialCsv(std::string_view input) {
  holdsTheContract([&] {
    const auto trial = maneuvers::parseTrial(std::string(input), "trial.csv");
    (void)maneuvers::trialPieces(trial, 2.0);
    const auto back = maneuvers::parseTrial(maneuvers::trialCsv(trial), "written.csv");
    if (back.size() != trial.size()) throw std::logic_error("trial CSV: a written trial reads back with another size");
  });
}

void foamForces(std::string_view input) {
  if (input.empty()) return;
  const fs::path caseDir = scratch() / "case";
  fs::remove_all(caseDir);
  const std::string_view rest = input.substr(1);
  if (static_cast<unsigned char>(input[0]) % 2 == 0) {
    writeScratch("case/postProcessing/forces/0/forces.dat", rest);
  } else {
    const auto cut = rest.find('\f');
    writeScratch("case/postProcessing/forces/0/force.dat", rest.substr(0, cut));
    writeScratch("case/postProcessing/forces/0/moment.dat",
                 cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 1));
  }
  try {
    const auto h = cfd::readFoamForces(caseDir);
    (void)cfd::judgeFoamConvergence(h, 20, 0.05, 1.0, 1.0);
  } catch (const std::runtime_error&) {  // InputError included
  }
}

Target target(std::string_view name) {
  if (name == "coefficient_set") return coefficientSet;
  if (name == "vehicle_file") return vehicleFile;
  if (name == "captive_matrix") return captiveMatrix;
  if (name == "case") return maneuverCase;
  if (name == "captive_csv") return captiveCsv;
  if (name == "foam_forces") return foamForces;
  if (name == "trial_csv") return trialCsv;
  return nullptr;
}

}  // namespace manta::fuzz
