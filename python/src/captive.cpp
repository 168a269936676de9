// Virtual captive tests: conditions, the embedded solver, single runs and matrices through the
// coefficient database, and the captive CSV.
#include "manta/cfd/captive.hpp"

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "manta/coefficients/database.hpp"
#include "manta/common/units.hpp"
#include "manta/pipeline/campaign.hpp"

namespace manta::python {

namespace co = manta::coefficients;

namespace {

co::CaptiveTest testOf(const std::string& name) {
  const auto t = co::captiveTestFromString(name);
  if (!t) throw py::value_error("unknown captive test \"" + name + "\" (known: " + co::captiveTestNames() + ")");
  return *t;
}

py::dict tableArrays(const std::vector<co::CaptiveRun>& runs) {
  const auto n = py::ssize_t(runs.size());
  py::list test;
  py::array_t<double> speed(n), drift(n), incidence(n), arm(n), rudder(n), planes(n), bow(n);
  py::array_t<double> loads({n, py::ssize_t(6)}), prime({n, py::ssize_t(6)});
  auto L = loads.mutable_unchecked<2>();
  auto P = prime.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& r = runs[std::size_t(i)];
    const auto& c = r.condition;
    test.append(std::string(co::toString(c.test)));
    speed.mutable_at(i) = c.speed;
    drift.mutable_at(i) = c.drift;
    incidence.mutable_at(i) = c.incidence;
    arm.mutable_at(i) = c.armRadius;
    rudder.mutable_at(i) = c.rudder;
    planes.mutable_at(i) = c.sternPlanes;
    bow.mutable_at(i) = c.bowPlanes;
    for (int k = 0; k < 6; ++k) L(i, k) = r.loads[k], P(i, k) = r.prime[k];
  }
  py::dict d;
  d["test"] = test;
  d["speed"] = speed;
  d["drift"] = drift;
  d["incidence"] = incidence;
  d["arm_radius"] = arm;
  d["rudder"] = rudder;
  d["stern_planes"] = planes;
  d["bow_planes"] = bow;
  d["loads"] = loads;
  d["prime"] = prime;
  return d;
}

}  // namespace

void bindCaptive(py::module_& m) {
  py::class_<co::CaptiveCondition>(m, "Condition",
                                   "A captive-test condition. Keywords in degrees as in test-matrix files; the "
                                   "attributes drift, incidence, rudder, stern_planes, bow_planes in radians.")
      .def(py::init([](const std::string& test, double speed, double driftDeg, double incidenceDeg, double armRadius,
                       double rudderDeg, double sternPlanesDeg, double bowPlanesDeg) {
             co::CaptiveCondition c;
             c.test = testOf(test);
             c.speed = speed;
             c.drift = radians(driftDeg);
             c.incidence = radians(incidenceDeg);
             c.armRadius = armRadius;
             c.rudder = radians(rudderDeg);
             c.sternPlanes = radians(sternPlanesDeg);
             c.bowPlanes = radians(bowPlanesDeg);
             return c;
           }),
           py::arg("test") = "straight", py::arg("speed") = 1.0, py::arg("drift_deg") = 0.0,
           py::arg("incidence_deg") = 0.0, py::arg("arm_radius_m") = 0.0, py::arg("rudder_deg") = 0.0,
           py::arg("stern_planes_deg") = 0.0, py::arg("bow_planes_deg") = 0.0)
      .def_property(
          "test", [](const co::CaptiveCondition& c) { return std::string(co::toString(c.test)); },
          [](co::CaptiveCondition& c, const std::string& t) { c.test = testOf(t); })
      .def_readwrite("speed", &co::CaptiveCondition::speed, "[m/s]")
      .def_readwrite("drift", &co::CaptiveCondition::drift, "β [rad]")
      .def_readwrite("incidence", &co::CaptiveCondition::incidence, "α [rad]")
      .def_readwrite("arm_radius", &co::CaptiveCondition::armRadius, "R [m] (0: no rotation)")
      .def_readwrite("rudder", &co::CaptiveCondition::rudder, "δr [rad]")
      .def_readwrite("stern_planes", &co::CaptiveCondition::sternPlanes, "δs [rad]")
      .def_readwrite("bow_planes", &co::CaptiveCondition::bowPlanes, "δb [rad]")
      .def("velocity", &co::CaptiveCondition::velocity, "body-origin velocity (u, v, w) [m/s]")
      .def("rotation", &co::CaptiveCondition::rotation, "rotation (p, q, r) [rad/s]")
      .def("__repr__", [](const co::CaptiveCondition& c) {
        return "<Condition " + std::string(co::toString(c.test)) + " U=" + std::to_string(c.speed) + ">";
      });
  m.attr("captive_tests") = [] {
    py::list l;
    for (auto t : co::kCaptiveTests) l.append(std::string(co::toString(t)));
    return l;
  }();

  py::class_<co::CaptiveRun>(m, "CaptiveRun", "One run: its condition, loads and diagnostics.")
      .def_readonly("condition", &co::CaptiveRun::condition)
      .def_readonly("loads", &co::CaptiveRun::loads, "X Y Z [N], K M N [N m] about the origin, body axes")
      .def_readonly("prime", &co::CaptiveRun::prime, "X′ … N′ (½ρU²L², ½ρU²L³)")
      .def_readonly("panels", &co::CaptiveRun::panels)
      .def_readonly("wall_time", &co::CaptiveRun::wallTime, "[s]")
      .def_readonly("solver", &co::CaptiveRun::solver)
      .def_readonly("notes", &co::CaptiveRun::notes);

  py::class_<co::CaptiveTable>(m, "CaptiveTable", "Runs and where they came from (a captive CSV, a batch).")
      .def(py::init<std::string, std::vector<co::CaptiveRun>>(), py::arg("source"), py::arg("runs"))
      .def_readonly("source", &co::CaptiveTable::source)
      .def_readonly("runs", &co::CaptiveTable::runs)
      .def("__len__", [](const co::CaptiveTable& t) { return t.runs.size(); })
      .def(
          "arrays", [](const co::CaptiveTable& t) { return tableArrays(t.runs); },
          "the runs as numpy arrays: test (names), speed, drift, incidence, arm_radius, rudder, stern_planes, "
          "bow_planes (SI), loads and prime (N × 6)")
      .def(
          "to_csv",
          [](const co::CaptiveTable& t) {
            std::string s = co::captiveCsvHeader();
            for (const auto& r : t.runs) s += co::captiveCsvRow(r);
            return s;
          },
          "the runs as captive CSV text");
  m.def("read_captive_csv", &co::readCaptiveCsv, py::arg("path"), "Reads a captive CSV (manta's or measured).");

  py::class_<cfd::CaptiveBatch>(m, "CaptiveBatch", "What a batch did: runs, computed, served, failures, wall time.")
      .def_readonly("runs", &cfd::CaptiveBatch::runs)
      .def_readonly("computed", &cfd::CaptiveBatch::computed)
      .def_readonly("served", &cfd::CaptiveBatch::served, "runs served from the database")
      .def_property_readonly(
          "failures",
          [](const cfd::CaptiveBatch& b) {
            py::list l;
            for (const auto& f : b.failures) l.append(py::make_tuple(f.caseName, f.what(), f.pending));
            return l;
          },
          "[(case, message, pending)]")
      .def_readonly("wall_time", &cfd::CaptiveBatch::wallTime, "[s]")
      .def("table", &cfd::CaptiveBatch::table, py::arg("source") = "python batch");

  py::class_<cfd::PanelCaptiveOptions>(m, "PanelOptions",
                                       "Settings of the embedded solver (cfd/captive.hpp); every one enters the "
                                       "campaign key of the database.")
      .def(
          py::init([](const std::string& deflection, const std::string& wake, const std::vector<std::string>& without) {
            cfd::PanelCaptiveOptions o;
            const auto d = enumFromName(cfd::kDeflectionModelNames, deflection);
            if (!d) throw py::value_error("deflection: expected " + enumNameList(cfd::kDeflectionModelNames));
            const auto w = enumFromName(cfd::kWakeModelNames, wake);
            if (!w) throw py::value_error("wake: expected " + enumNameList(cfd::kWakeModelNames));
            o.deflection = *d;
            o.wake = *w;
            cfd::switchOffCorrections(o, without);
            return o;
          }),
          py::arg("deflection") = "linearised", py::arg("wake") = "body",
          py::arg("without") = std::vector<std::string>{},
          "`without`: corrections to switch off (manta.viscous_corrections; ring-lift the ring wings' Kutta condition, "
          "deflection-drag the linearised deflections' Trefftz-plane drag, dalembert the axial flow's pressure-drag "
          "residue taken out)")
      .def_readwrite("friction", &cfd::PanelCaptiveOptions::friction)
      .def_readwrite("junction_drag", &cfd::PanelCaptiveOptions::junctionDrag)
      .def_readwrite("dalembert", &cfd::PanelCaptiveOptions::dAlembert)
      .def_readwrite("hull_crossflow", &cfd::PanelCaptiveOptions::hullCrossFlow)
      .def_readwrite("appendage_crossflow", &cfd::PanelCaptiveOptions::appendageCrossFlow)
      .def_readwrite("hull_lift", &cfd::PanelCaptiveOptions::hullViscousLift)
      .def_readwrite("hopkins_crossflow", &cfd::PanelCaptiveOptions::hopkinsCrossFlow)
      .def_readwrite("boundary_layer", &cfd::PanelCaptiveOptions::appendageBoundaryLayer)
      .def_readwrite("tail_wake", &cfd::PanelCaptiveOptions::tailInHullWake)
      .def_readwrite("section_lift", &cfd::PanelCaptiveOptions::viscousSectionLift)
      .def_readwrite("ring_lift", &cfd::PanelCaptiveOptions::ringLift)
      .def(
          "settings_key",
          [](const cfd::PanelCaptiveOptions& o, const Vehicle& v) {
            return pipeline::campaignSettings(o, v.file.reference);
          },
          py::arg("vehicle"), "the campaign key of these settings for a vehicle");
  m.attr("viscous_corrections") = [] {
    py::list l;
    for (const auto& c : cfd::kViscousCorrections) l.append(std::string(c.name));
    return l;
  }();

  py::class_<PanelSolver>(m, "PanelSolver", "The embedded solver (panel method + viscous corrections) of a vehicle.")
      .def(py::init([](const Vehicle& v, const cfd::PanelCaptiveOptions& options, int panels) {
             auto p = std::make_unique<PanelSolver>();
             p->vehicle = std::make_shared<const Vehicle>(v);
             p->options = options;
             p->options.mesh = panels > 0 ? cfd::MeshOptions::forPanelCount(v.file.vehicle, panels) : v.file.mesh;
             p->solver = cfd::makePanelCaptiveSolver(p->vehicle->file.vehicle, p->options, p->vehicle->file.reference);
             return p;
           }),
           py::arg("vehicle"), py::arg("options") = cfd::PanelCaptiveOptions{}, py::arg("panels") = 4000,
           "`panels`: target panel count (0: the vehicle file's [mesh])")
      .def_property_readonly("name", [](const PanelSolver& s) { return s.solver->name(); })
      .def_property_readonly("options", [](const PanelSolver& s) { return s.options; })
      .def(
          "run",
          [](PanelSolver& s, const co::CaptiveCondition& c) {
            py::gil_scoped_release release;
            return s.solver->run(c);
          },
          py::arg("condition"), "One run (the first one factorises the influence matrix).")
      .def(
          "added_mass", [](PanelSolver& s) { return *s.solver->addedMass(); },
          "6 × 6 added-mass matrix about the origin, body axes, SI")
      .def(
          "run_matrix",
          [](PanelSolver& s, const std::vector<co::CaptiveCondition>& matrix,
             const std::optional<std::filesystem::path>& csvPath, const std::optional<std::filesystem::path>& database,
             const py::object& progress) {
            const std::filesystem::path csv = csvPath.value_or(std::filesystem::path());
            const MessageHandler handler = messageHandler(progress);
            std::unique_ptr<co::Database> db;
            if (database) db = std::make_unique<co::Database>(*database);
            const cfd::CaptiveStore store = pipeline::captiveStore(
                db.get(), pipeline::panelIdentity(co::fingerprint(s.vehicle->text), s.vehicle->file, s.options));
            py::gil_scoped_release release;
            return cfd::runMatrix(*s.solver, matrix, csv, store, handler);
          },
          py::arg("matrix"), py::arg("csv") = py::none(), py::arg("database") = py::none(),
          py::arg("progress") = py::none(),
          "Runs a matrix: through the database if given (finished runs served, new ones stored as they finish), "
          "rows to `csv`; progress(level, text, done, total) is called per run.");

  m.def("seed_matrix", &cfd::seedMatrix, "The seed's Table 2 matrix.");
  m.def("embedded_matrix", &cfd::embeddedMatrix, py::arg("length"), py::arg("speed") = cfd::kSeedSpeed,
        "The embedded solver's default matrix for a reference length [m] and test speed [m/s] (the seed's "
        "conditions kept nondimensional).");
  m.def("read_matrix", &cfd::readCaptiveMatrix, py::arg("path"), "A test matrix file (TOML, [[run]] tables).");
  m.def(
      "added_mass_prime",
      [](const Eigen::Matrix<double, 6, 6>& M, double rho, double length) {
        return cfd::addedMassPrime(M, rho, length);
      },
      py::arg("added_mass"), py::arg("rho"), py::arg("length"), "m_ij / (½ρ L^(3 + [i ≥ 3] + [j ≥ 3]))");
}

}  // namespace manta::python
