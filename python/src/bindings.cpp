#include "bindings.hpp"

#include "manta/common/input_error.hpp"
#include "manta/eom/vehicle_model.hpp"
#include "manta/maneuvers/maneuvers.hpp"

namespace manta::python {

MessageHandler messageHandler(const py::object& callback) {
  if (callback.is_none()) return {};
  // The handler is copied and dropped by library code that runs without the GIL: the callable
  // is held by a shared pointer whose deleter takes the GIL.
  std::shared_ptr<py::object> held(new py::object(callback), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [held](const Message& msg) {
    py::gil_scoped_acquire gil;
    const py::object& callback = *held;
    const char* level = msg.level == MessageLevel::Progress ? "progress"
                        : msg.level == MessageLevel::Info   ? "info"
                                                            : "warning";
    callback(level, msg.text, msg.done, msg.total);
  };
}

py::object fromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::dict timeSeries(const eom::SimulationResult& sim) {
  namespace ix = eom::idx;
  const auto n = py::ssize_t(sim.samples.size());
  const char* names[] = {"t", "x0", "y0", "z0",   "phi", "theta", "psi", "u",      "v",      "w",      "p",
                         "q", "r",  "U",  "beta", "dr",  "ds",    "db",  "dr_cmd", "ds_cmd", "db_cmd", "uc"};
  constexpr int channels = std::size(names);
  std::vector<py::array_t<double>> arrays;
  std::vector<double*> data;
  for (int c = 0; c < channels; ++c) {
    arrays.emplace_back(n);
    data.push_back(arrays.back().mutable_data());
  }
  py::array_t<double> state({n, py::ssize_t(ix::count)});
  auto st = state.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& s = sim.samples[std::size_t(i)];
    const auto& x = s.x;
    const double row[channels] = {s.t,
                                  x[ix::x0],
                                  x[ix::y0],
                                  x[ix::z0],
                                  x[ix::phi],
                                  x[ix::theta],
                                  x[ix::psi],
                                  x[ix::u],
                                  x[ix::v],
                                  x[ix::w],
                                  x[ix::p],
                                  x[ix::q],
                                  x[ix::r],
                                  maneuvers::speedOf(x),
                                  maneuvers::driftOf(x),
                                  x[ix::dr],
                                  x[ix::ds],
                                  x[ix::db],
                                  s.cmd.rudder,
                                  s.cmd.sternPlanes,
                                  s.cmd.bowPlanes,
                                  s.cmd.commandSpeed};
    for (int c = 0; c < channels; ++c) data[c][i] = row[c];
    for (int k = 0; k < ix::count; ++k) st(i, k) = x[k];
  }
  py::dict d;
  for (int c = 0; c < channels; ++c) d[names[c]] = arrays[c];
  d["state"] = state;
  return d;
}

}  // namespace manta::python

PYBIND11_MODULE(_manta, m) {
  namespace py = pybind11;
  m.doc() = "manta: submarine maneuvering toolkit (C++ core). Import the package `manta`, not this module.";
  // Bad input raises manta.InputError (a ValueError) with the same "FILE: KEY: reason" message
  // as the command line; bad options raise ValueError, failed computations RuntimeError.
  py::register_exception<manta::InputError>(m, "InputError", PyExc_ValueError);
  manta::python::bindSets(m);
  manta::python::bindGeometry(m);
  manta::python::bindCaptive(m);
  manta::python::bindFits(m);
  manta::python::bindManeuvers(m);
  manta::python::bindPipeline(m);
}
