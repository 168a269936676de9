// The Python module `manta` (pybind11): shared declarations of its parts. Each bind* function
// adds one stage of the pipeline to the module; bindings.cpp holds the conversions they share.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <string>

#include "manta/cfd/captive.hpp"
#include "manta/cfd/vehicle_file.hpp"
#include "manta/common/messages.hpp"
#include "manta/eom/simulator.hpp"

namespace manta::python {

namespace py = pybind11;

/// A vehicle file as Python holds it: the parsed description, where it came from and its text
/// (whose fingerprint identifies its campaigns in the database).
struct Vehicle {
  cfd::VehicleFile file;
  std::filesystem::path path;
  std::string text;
};

/// The embedded solver of one vehicle with its options (the campaign key comes from both).
struct PanelSolver {
  std::shared_ptr<const Vehicle> vehicle;
  cfd::PanelCaptiveOptions options;
  std::unique_ptr<cfd::CaptiveSolver> solver;
};

/// A Python callable(level, text, done, total) as a message handler; None: messages dropped.
/// Calls take the GIL.
MessageHandler messageHandler(const py::object& callback);

/// Parses JSON text into Python objects (json.loads).
py::object fromJson(const std::string& text);

/// A simulation's samples as a dict of numpy arrays in SI units: t, x0, y0, z0, phi, theta, psi,
/// u, v, w, p, q, r, U, beta, dr, ds, db, dr_cmd, ds_cmd, db_cmd, uc, and `state` (N × 15).
py::dict timeSeries(const eom::SimulationResult& sim);

void bindSets(py::module_& m);
void bindGeometry(py::module_& m);
void bindCaptive(py::module_& m);
void bindFits(py::module_& m);
void bindManeuvers(py::module_& m);
void bindPipeline(py::module_& m);

}  // namespace manta::python
