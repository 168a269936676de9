// Maneuvers and stability: every standard maneuver with its time series (numpy, SI) and metrics
// (the dict of the JSON output's "metrics"), free simulation under a controller written in
// Python, the stability indices and the linearised model's eigenvalues.
#include <optional>

#include "bindings.hpp"
#include "manta/common/units.hpp"
#include "manta/maneuvers/report.hpp"

namespace manta::python {

namespace mv = manta::maneuvers;
namespace co = manta::coefficients;

namespace {

// A maneuver runs on a VehicleModel; a CoefficientSet given instead is made into one.
struct ModelArg {
  std::optional<eom::VehicleModel> owned;
  const eom::VehicleModel* model = nullptr;
  explicit ModelArg(const py::object& o) {
    if (py::isinstance<eom::VehicleModel>(o)) {
      model = &o.cast<const eom::VehicleModel&>();
    } else if (py::isinstance<co::CoefficientSet>(o)) {
      owned.emplace(o.cast<const co::CoefficientSet&>());
      model = &*owned;
    } else {
      throw py::type_error("expected a manta.VehicleModel or a manta.CoefficientSet");
    }
  }
};

// The maneuver options from keywords: speed [m/s] (default the set's reference speed),
// duration, approach, sample [s], rtol, atol, method ("bdf" | "adams"), max_step [s],
// depth_keeping (bool).
mv::ManeuverOptions maneuverOptions(const eom::VehicleModel& model, const py::kwargs& kw) {
  mv::ManeuverOptions o;
  o.speed = model.set().reference.speed;
  for (const auto& [key, value] : kw) {
    const std::string k = py::str(key);
    if (k == "speed") {
      if (!value.is_none()) o.speed = value.cast<double>();
    } else if (k == "duration") {
      o.duration = value.cast<double>();
    } else if (k == "approach") {
      o.approachTime = value.cast<double>();
    } else if (k == "sample") {
      o.sampleInterval = value.cast<double>();
    } else if (k == "rtol") {
      o.integrator.relativeTolerance = value.cast<double>();
    } else if (k == "atol") {
      o.integrator.absoluteTolerance = value.cast<double>();
    } else if (k == "max_step") {
      o.integrator.maxStep = value.cast<double>();
    } else if (k == "method") {
      const auto m = eom::integrationMethodFromString(value.cast<std::string>());
      if (!m) throw py::value_error("method: expected \"bdf\" or \"adams\"");
      o.integrator.method = *m;
    } else if (k == "depth_keeping") {
      o.depthKeeping.enabled = value.cast<bool>();
    } else {
      throw py::type_error("unknown maneuver option '" + k +
                           "' (speed, duration, approach, sample, rtol, atol, max_step, method, depth_keeping)");
    }
  }
  return o;
}

py::dict result(const std::string& json, const eom::SimulationResult& sim) {
  const py::object doc = fromJson(json);
  py::dict d;
  d["metrics"] = doc["metrics"];
  d["warnings"] = doc.contains("warnings") ? doc["warnings"] : py::list();
  d["time_series"] = timeSeries(sim);
  d["ok"] = sim.status.ok();
  d["status"] = sim.status.message;
  d["json"] = doc;
  return d;
}

// A controller written in Python: f(t, state) -> {"rudder", "stern_planes", "bow_planes",
// "speed"} (radians, m/s; missing keys: 0, and the approach speed for "speed"). As a control law
// it is called at every right-hand-side evaluation; sampled, at each output step, its commands
// held until the next one. An exception in it stops the run (an event) and is raised again.
class PythonController final : public eom::Controller {
 public:
  PythonController(py::object f, double speed, bool law) : f_(std::move(f)), speed_(speed), law_(law) {}
  eom::Commands commands(double t, const double* x) const override { return law_ ? call(t, x) : held_; }
  int eventCount() const override { return law_ ? 1 : 0; }
  void eventFunctions(double, const double*, double* g) const override { g[0] = error_ ? -1.0 : 1.0; }
  Action onEvent(double, const double*, const int*) override { return error_ ? Action::Stop : Action::Continue; }
  eom::Commands call(double t, const double* x) const {
    if (error_) return held_;
    try {
      py::array_t<double> state(eom::idx::count);
      std::copy(x, x + eom::idx::count, state.mutable_data());
      const py::object r = f_(t, state);
      eom::Commands c;
      c.commandSpeed = speed_;
      if (!r.is_none()) {
        const py::dict d = r.cast<py::dict>();
        for (const auto& [key, value] : d) {
          const std::string k = py::str(key);
          const double v = value.cast<double>();
          if (k == "rudder")
            c.rudder = v;
          else if (k == "stern_planes")
            c.sternPlanes = v;
          else if (k == "bow_planes")
            c.bowPlanes = v;
          else if (k == "speed")
            c.commandSpeed = v;
          else
            throw py::value_error("controller: unknown command '" + k + "' (rudder, stern_planes, bow_planes, speed)");
        }
      }
      held_ = c;
      return c;
    } catch (py::error_already_set& e) {
      error_ = std::make_unique<py::error_already_set>(std::move(e));
    } catch (py::builtin_exception& e) {  // value_error, type_error …: raised as themselves
      e.set_error();
      error_ = std::make_unique<py::error_already_set>();
    } catch (const std::exception& e) {
      error_ = std::make_unique<py::error_already_set>(
          (PyErr_SetString(PyExc_RuntimeError, e.what()), py::error_already_set()));
    }
    return held_;
  }
  void hold(double t, const double* x) { held_ = call(t, x); }
  void rethrow() {
    if (error_) {
      auto e = std::move(error_);
      throw std::move(*e);
    }
  }

 private:
  py::object f_;
  double speed_;
  bool law_;
  mutable eom::Commands held_;
  mutable std::unique_ptr<py::error_already_set> error_;
};

}  // namespace

void bindManeuvers(py::module_& m) {
  py::class_<eom::VehicleModel>(m, "VehicleModel",
                                "The equations of motion of a coefficient set (build once, run many maneuvers).")
      .def(py::init<const co::CoefficientSet&>(), py::arg("set"))
      .def_property_readonly("set", &eom::VehicleModel::set)
      .def_property_readonly("length", &eom::VehicleModel::length)
      .def_property_readonly("mass", &eom::VehicleModel::mass)
      .def_property_readonly("mass_matrix", &eom::VehicleModel::massMatrix, "M_RB + M_A [SI]")
      .def_property_readonly("added_mass_matrix", &eom::VehicleModel::addedMassMatrix)
      .def_property_readonly("missing_coefficients", &eom::VehicleModel::missingCoefficients);

  m.def(
      "turning_circle",
      [](const py::object& model, double rudderDeg, const py::kwargs& kw) {
        const ModelArg a(model);
        const auto o = maneuverOptions(*a.model, kw);
        const auto r = mv::turningCircle(*a.model, radians(rudderDeg), o);
        return result(mv::turningCircleJson(*a.model, r, o), r.simulation);
      },
      py::arg("model"), py::arg("rudder_deg") = 20.0,
      "Turning circle at δr [deg] (+ trailing edge to port). Options: speed, duration, approach, sample, rtol, "
      "atol, max_step, method, depth_keeping. Returns {metrics, time_series, warnings, ok, status, json}.");
  m.def(
      "zigzag",
      [](const py::object& model, double deflectionDeg, double switchDeg, int executes, const std::string& plane,
         const py::kwargs& kw) {
        const ModelArg a(model);
        const auto o = maneuverOptions(*a.model, kw);
        if (plane != "horizontal" && plane != "vertical") throw py::value_error("plane: horizontal or vertical");
        const auto r =
            mv::zigzag(*a.model, plane == "horizontal" ? mv::ZigzagPlane::Horizontal : mv::ZigzagPlane::Vertical,
                       radians(deflectionDeg), radians(switchDeg), executes, o);
        return result(mv::zigzagJson(*a.model, r, o), r.simulation);
      },
      py::arg("model"), py::arg("deflection_deg") = 20.0, py::arg("switch_deg") = 20.0, py::arg("executes") = 4,
      py::arg("plane") = "horizontal", "Zig-zag δ/ψ (horizontal) or δs/θ (vertical).");
  m.def(
      "spiral",
      [](const py::object& model, double maxRudderDeg, double stepDeg, double hold, const py::kwargs& kw) {
        const ModelArg a(model);
        const auto o = maneuverOptions(*a.model, kw);
        const auto r = mv::spiral(*a.model, radians(maxRudderDeg), radians(stepDeg), hold, o);
        return result(mv::spiralJson(*a.model, r, o), r.simulation);
      },
      py::arg("model"), py::arg("max_rudder_deg") = 20.0, py::arg("step_deg") = 2.0, py::arg("hold") = 120.0,
      "Dieudonné spiral, both branches.");
  m.def(
      "pullout",
      [](const py::object& model, double rudderDeg, double turnTime, double releaseTime, const py::kwargs& kw) {
        const ModelArg a(model);
        const auto o = maneuverOptions(*a.model, kw);
        const auto r = mv::pullOut(*a.model, radians(rudderDeg), turnTime, releaseTime, o);
        const py::object doc = fromJson(mv::pullOutJson(*a.model, r, o));
        py::dict d;
        d["metrics"] = doc["metrics"];
        d["time_series"] = py::make_tuple(timeSeries(r.simulation[0]), timeSeries(r.simulation[1]));
        d["ok"] = r.simulation[0].status.ok() && r.simulation[1].status.ok();
        d["json"] = doc;
        return d;
      },
      py::arg("model"), py::arg("rudder_deg") = 20.0, py::arg("turn_time") = 300.0, py::arg("release_time") = 300.0,
      "Pull-out from the +δr and −δr turns (two time series).");
  m.def(
      "stability",
      [](const py::object& model, std::optional<double> speed) {
        const ModelArg a(model);
        const auto& set = a.model->set();
        const double U = speed ? *speed : set.reference.speed;
        const auto h = mv::horizontalStability(set);
        const auto v = mv::verticalStability(set, U);
        const auto lin = mv::linearise(*a.model, U);
        py::dict d = fromJson(mv::stabilityJson(*a.model, h, v, lin));
        d["eigenvalues"] = py::array(py::cast(lin.eigenvalues));
        d["eigenvalues_prime"] = py::array(py::cast(lin.eigenvaluesPrime));
        d["A"] = lin.A;
        d["summary"] = mv::stabilitySummary(*a.model, h, v, lin);
        return d;
      },
      py::arg("model"), py::arg("speed") = py::none(),
      "G_h, G_v, lever arms, critical speeds (the stability JSON as a dict) with the linearised model's "
      "eigenvalues [1/s] and A matrix (states u v w p q r φ θ).");
  m.def(
      "simulate",
      [](const py::object& model, const py::object& controller, double duration, const std::string& mode,
         std::optional<Eigen::Matrix<double, eom::idx::count, 1>> x0, const py::kwargs& kw) {
        const ModelArg a(model);
        const auto o = maneuverOptions(*a.model, kw);
        if (mode != "law" && mode != "sampled") throw py::value_error("mode: \"law\" or \"sampled\"");
        if (!(duration > 0)) throw py::value_error("duration must be positive [s]");
        o.validate(*a.model);
        PythonController c(controller, o.speed, mode == "law");
        const eom::StateVector start = x0 ? eom::StateVector(*x0) : eom::straightAhead(o.speed);
        eom::SimulationResult sim;
        if (mode == "law") {
          sim = eom::simulate(*a.model, c, start, 0.0, duration, o.sampleInterval, o.integrator);
        } else {
          // Zero-order hold: one integration per output interval from the last state.
          eom::StateVector x = start;
          double t = 0;
          c.hold(t, x.data());
          sim.samples.push_back({t, x, c.commands(t, x.data())});
          while (t < duration - 1e-12 && sim.status.ok()) {
            const double t1 = std::min(duration, t + o.sampleInterval);
            auto part = eom::simulate(*a.model, c, x, t, t1, t1 - t, o.integrator);
            sim.status = part.status;
            sim.stats.steps += part.stats.steps;
            sim.stats.rhsEvaluations += part.stats.rhsEvaluations;
            if (!part.status.ok() || part.samples.empty()) break;
            x = part.samples.back().x;
            t = part.samples.back().t;
            c.hold(t, x.data());
            c.rethrow();
            sim.samples.push_back({t, x, c.commands(t, x.data())});
          }
        }
        c.rethrow();
        py::dict d;
        d["time_series"] = timeSeries(sim);
        d["ok"] = sim.status.ok();
        d["status"] = sim.status.message;
        d["steps"] = sim.stats.steps;
        return d;
      },
      py::arg("model"), py::arg("controller"), py::arg("duration"), py::arg("mode") = "sampled",
      py::arg("x0") = py::none(),
      "Free simulation under controller(t, state) -> {rudder, stern_planes, bow_planes [rad], speed [m/s]}: "
      "mode 'sampled' calls it at each output step and holds its commands, 'law' at every right-hand-side "
      "evaluation (it must then be continuous). State layout: u v w p q r x0 y0 z0 φ θ ψ δr δs δb (SI).");
  m.def("straight_ahead", &eom::straightAhead, py::arg("speed"), "The straight, level state at speed U [m/s].");
}

}  // namespace manta::python
