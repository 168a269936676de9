#include "manta/maneuvers/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "manta/common/units.hpp"

namespace manta::maneuvers {

namespace ix = eom::idx;
using nlohmann::json;

namespace {

json opt(const std::optional<double>& v, double scale = 1.0) { return v ? json(*v * scale) : json(nullptr); }

json vehicleJson(const eom::VehicleModel& model) {
  const auto& s = model.set();
  return {{"name", s.vehicleName},
          {"configuration", s.configuration},
          {"coefficient_set", s.sourceFile},
          {"reference_length_m", s.reference.length},
          {"length_name", s.reference.lengthName},
          {"origin_aft_of_nose_m", s.reference.originAftOfNose},
          {"rho", s.reference.rho},
          {"missing_coefficients", model.missingCoefficients()},
          {"estimates", [&] {
             json a = json::array();
             for (const auto& e : s.estimates) a.push_back(e.key);
             return a;
           }()}};
}

json statsJson(const eom::SimulationResult& sim) {
  const auto& st = sim.stats;
  return {{"status", sim.status.message},
          {"ok", sim.status.ok()},
          {"steps", st.steps},
          {"rhs_evaluations", st.rhsEvaluations},
          {"jacobian_evaluations", st.jacobianEvaluations},
          {"error_test_failures", st.errorTestFailures},
          {"nonlinear_iterations", st.nonlinearIterations},
          {"root_evaluations", st.rootEvaluations},
          {"reinitialisations", st.reinitialisations}};
}

json optionsJson(const ManeuverOptions& o) {
  return {{"speed_m_s", o.speed},
          {"duration_s", o.duration},
          {"approach_time_s", o.approachTime},
          {"sample_interval_s", o.sampleInterval},
          {"depth_keeping",
           {{"enabled", o.depthKeeping.enabled},
            {"k_theta", o.depthKeeping.kTheta},
            {"k_q", o.depthKeeping.kQ},
            {"k_z", o.depthKeeping.kZ}}},
          {"integrator",
           {{"method", eom::toString(o.integrator.method)},
            {"rtol", o.integrator.relativeTolerance},
            {"atol", o.integrator.absoluteTolerance}}}};
}

std::string cplx(std::complex<double> z) {
  if (std::abs(z.imag()) < 1e-12) return fmt::format("{:+.6f}", z.real());
  return fmt::format("{:+.6f} {} {:.6f}i", z.real(), z.imag() < 0 ? '-' : '+', std::abs(z.imag()));
}

json cplxJson(std::complex<double> z) { return json::array({z.real(), z.imag()}); }

}  // namespace

std::string timeSeriesCsv(const eom::SimulationResult& sim) {
  std::ostringstream o;
  o << "t_s,x0_m,y0_m,z0_m,phi_deg,theta_deg,psi_deg,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,U_m_s,beta_deg,"
       "dr_deg,ds_deg,db_deg,dr_cmd_deg,ds_cmd_deg,uc_m_s\n";
  for (const auto& s : sim.samples) {
    const auto& x = s.x;
    o << fmt::format(
        "{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},"
        "{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n",
        s.t, x[ix::x0], x[ix::y0], x[ix::z0], x[ix::phi] * kDegPerRad, x[ix::theta] * kDegPerRad,
        x[ix::psi] * kDegPerRad, x[ix::u], x[ix::v], x[ix::w], x[ix::p] * kDegPerRad, x[ix::q] * kDegPerRad,
        x[ix::r] * kDegPerRad, speedOf(x), driftOf(x) * kDegPerRad, x[ix::dr] * kDegPerRad, x[ix::ds] * kDegPerRad,
        x[ix::db] * kDegPerRad, s.cmd.rudder * kDegPerRad, s.cmd.sternPlanes * kDegPerRad, s.cmd.commandSpeed);
  }
  return o.str();
}

namespace {
json lossJson(const LossOfControl& l) {
  return l.lost ? json{{"lost", true}, {"time_s", l.time}, {"what", l.what}} : json{{"lost", false}};
}

std::string lossLine(const LossOfControl& l, const char* maneuver) {
  return l.lost ? fmt::format(
                      "  LOSS OF CONTROL at t = {:.1f} s: {}; this run is not a {} and its figures are not "
                      "its metrics\n",
                      l.time, l.what, maneuver)
                : std::string();
}
}  // namespace

std::string turningCircleJson(const eom::VehicleModel& model, const TurningCircleResult& r, const ManeuverOptions& o) {
  const auto& m = r.metrics;
  const double L = model.length();
  json j = {{"maneuver", "turning_circle"},
            {"vehicle", vehicleJson(model)},
            {"options", optionsJson(o)},
            {"conventions",
             "positions of the body origin, NED earth axes, approach along +x0; beta = atan2(-v, u) at the origin; "
             "rudder + = trailing edge to port"},
            {"metrics",
             {{"rudder_deg", m.rudder * kDegPerRad},
              {"turn_direction", m.turnDirection > 0 ? "starboard" : "port"},
              {"advance_m", opt(m.advance)},
              {"transfer_m", opt(m.transfer)},
              {"tactical_diameter_m", opt(m.tacticalDiameter)},
              {"advance_over_L", opt(m.advance, 1 / L)},
              {"transfer_over_L", opt(m.transfer, 1 / L)},
              {"tactical_diameter_over_L", opt(m.tacticalDiameter, 1 / L)},
              {"time_to_90_s", opt(m.timeTo90)},
              {"time_to_180_s", opt(m.timeTo180)},
              {"steady_turning_diameter_m", m.steadyDiameter},
              {"steady_turning_diameter_over_L", m.steadyDiameter / L},
              {"steady_yaw_rate_deg_s", m.steadyYawRate * kDegPerRad},
              {"steady_yaw_rate_prime", m.steadyYawRatePrime},
              {"drift_angle_deg", m.driftAngle * kDegPerRad},
              {"speed_ratio", m.speedRatio},
              {"steady_heel_deg", m.steadyHeel * kDegPerRad},
              {"max_heel_deg", m.maxHeel * kDegPerRad},
              {"time_of_max_heel_s", m.timeOfMaxHeel},
              {"depth_change_m", m.depthChange},
              {"max_depth_excursion_m", m.maxDepthExcursion},
              {"steady_pitch_deg", m.steadyPitch * kDegPerRad},
              {"max_pitch_deg", m.maxPitch * kDegPerRad},
              {"steady", m.steady}}},
            {"warnings", r.warnings},
            {"loss_of_control", lossJson(r.lossOfControl)},
            {"integrator", statsJson(r.simulation)}};
  return j.dump(2) + "\n";
}

std::string zigzagJson(const eom::VehicleModel& model, const ZigzagResult& r, const ManeuverOptions& o) {
  const auto& m = r.metrics;
  json os = json::array(), ot = json::array(), ex = json::array(), dz = json::array();
  for (double a : m.overshootAngles) os.push_back(a * kDegPerRad);
  for (double t : m.overshootTimes) ot.push_back(t);
  for (double t : m.executeTimes) ex.push_back(t);
  for (double z : m.depthOvershoots) dz.push_back(z);
  json j = {{"maneuver", m.plane == ZigzagPlane::Horizontal ? "zigzag" : "vertical_zigzag"},
            {"vehicle", vehicleJson(model)},
            {"options", optionsJson(o)},
            {"metrics",
             {{"deflection_deg", m.deflection * kDegPerRad},
              {"switch_angle_deg", m.switchAngle * kDegPerRad},
              {"execute_times_s", ex},
              {"overshoot_angles_deg", os},
              {"overshoot_times_s", ot},
              {"initial_turning_time_s", opt(m.initialTurningTime)},
              {"period_s", opt(m.period)},
              {"depth_overshoots_m", dz}}},
            {"warnings", r.warnings},
            {"loss_of_control", lossJson(r.lossOfControl)},
            {"integrator", statsJson(r.simulation)}};
  return j.dump(2) + "\n";
}

std::string pullOutJson(const eom::VehicleModel& model, const PullOutResult& r, const ManeuverOptions& o) {
  const auto& m = r.metrics;
  json j = {{"maneuver", "pull_out"},
            {"vehicle", vehicleJson(model)},
            {"options", optionsJson(o)},
            {"metrics",
             {{"rudder_deg", m.rudder * kDegPerRad},
              {"yaw_rate_before_deg_s", {m.yawRateBefore[0] * kDegPerRad, m.yawRateBefore[1] * kDegPerRad}},
              {"residual_yaw_rate_deg_s", {m.residualYawRate[0] * kDegPerRad, m.residualYawRate[1] * kDegPerRad}},
              {"stable", m.stable},
              {"verdict", enumName(kVerdictNames, m.verdict)},
              {"release_time_prime", m.releaseTimePrime}}},
            {"loss_of_control", lossJson(r.lossOfControl)},
            {"integrator", {statsJson(r.simulation[0]), statsJson(r.simulation[1])}}};
  return j.dump(2) + "\n";
}

std::string spiralJson(const eom::VehicleModel& model, const SpiralResult& r, const ManeuverOptions& o) {
  json pts = json::array();
  for (const auto& p : r.points)
    pts.push_back({{"rudder_deg", p.rudder * kDegPerRad},
                   {"yaw_rate_deg_s", p.yawRate * kDegPerRad},
                   {"yaw_rate_prime", p.yawRatePrime},
                   {"speed_m_s", p.speed},
                   {"branch", p.branch < 0 ? "down" : "up"}});
  json j = {{"maneuver", "spiral"},
            {"vehicle", vehicleJson(model)},
            {"options", optionsJson(o)},
            {"metrics",
             {{"hysteresis", r.hysteresis},
              {"loop_width_deg", r.loopWidth * kDegPerRad},
              {"settled", r.settled},
              {"loss_of_control", lossJson(r.lossOfControl)},
              {"hold_time_prime", r.holdTimePrime},
              {"verdict", enumName(kVerdictNames, r.verdict)}}},
            {"points", pts},
            {"integrator", statsJson(r.simulation)}};
  return j.dump(2) + "\n";
}

std::string stabilityJson(const eom::VehicleModel& model, const HorizontalStability& h, const VerticalStability& v,
                          const LinearisedModel& lin) {
  json eig = json::array();
  for (std::size_t i = 0; i < lin.eigenvalues.size(); ++i)
    eig.push_back({{"lambda_per_s", cplxJson(lin.eigenvalues[i])},
                   {"lambda_prime", cplxJson(lin.eigenvaluesPrime[i])},
                   {"horizontal_share", lin.horizontalShare[i]},
                   {"vertical_share", lin.verticalShare[i]}});
  json j = {
      {"vehicle", vehicleJson(model)},
      {"horizontal",
       {{"G_h", h.Gh},
        {"stable", h.stable},
        {"A", h.A},
        {"B", h.B},
        {"C", h.C},
        {"lever_sway_lv_prime", h.leverSway},
        {"lever_yaw_lr_prime", h.leverYaw},
        {"sway_neutral_point_aft_of_nose_m", model.set().reference.originAftOfNose - h.leverSway * model.length()},
        {"roots_prime", {cplxJson(h.roots[0]), cplxJson(h.roots[1])}},
        {"linear_turn_r_prime_per_rad", h.rPerRudder},
        {"linear_turn_v_prime_per_rad", h.vPerRudder}}},
      {"vertical",
       {{"G_v", v.Gv},
        {"speed_m_s", v.speed},
        {"stable_at_speed", v.stable},
        {"a3", v.a3},
        {"a2", v.a2},
        {"a1", v.a1},
        {"a0", v.a0},
        {"M_theta_prime", v.Mtheta},
        {"lever_heave_lw_prime", v.leverHeave},
        {"lever_pitch_lq_prime", v.leverPitch},
        {"heave_neutral_point_aft_of_nose_m", model.set().reference.originAftOfNose - v.leverHeave * model.length()},
        {"roots_prime", {cplxJson(v.roots[0]), cplxJson(v.roots[1]), cplxJson(v.roots[2])}},
        {"critical_speed_m_s", opt(v.criticalSpeed)},
        {"static_critical_speed_m_s", opt(v.staticCriticalSpeed)},
        {"minimum_stable_speed_m_s", opt(v.minimumStableSpeed)},
        {"stable_with_bg_at_some_speed", v.stableAtSomeSpeed},
        {"stern_plane_reversal_speed_m_s", opt(v.reversalSpeed)}}},
      {"linearised_6dof", {{"speed_m_s", lin.speed}, {"states", "u v w p q r phi theta"}, {"eigenvalues", eig}}}};
  return j.dump(2) + "\n";
}

std::string turningCircleSummary(const eom::VehicleModel& model, const TurningCircleResult& r,
                                 const ManeuverOptions& o) {
  const auto& m = r.metrics;
  const double L = model.length();
  auto val = [&](const std::optional<double>& v) {
    return v ? fmt::format("{:9.2f} m  ({:6.3f} L)", *v, *v / L) : std::string("  not reached");
  };
  std::string s;
  s += fmt::format("Turning circle: {} ({}), U0 = {:.3f} m/s, rudder {:+.1f} deg, depth keeping {}\n",
                   model.set().vehicleName, model.set().configuration, o.speed, m.rudder * kDegPerRad,
                   o.depthKeeping.enabled ? "on" : "off (planes fixed)");
  s += lossLine(r.lossOfControl, "turning circle");
  s += fmt::format("  turn to {}; positions of the body origin ({:.3f} m aft of the nose), L = {:.3f} m ({})\n",
                   m.turnDirection > 0 ? "starboard" : "port", model.set().reference.originAftOfNose, L,
                   model.set().reference.lengthName);
  s += "  advance              " + val(m.advance) + "\n";
  s += "  transfer             " + val(m.transfer) + "\n";
  s += "  tactical diameter    " + val(m.tacticalDiameter) + "\n";
  s += fmt::format("  steady diameter      {:9.2f} m  ({:6.3f} L)   2 U_h / |psi_dot| (steady)\n", m.steadyDiameter,
                   m.steadyDiameter / L);
  s += fmt::format("  steady yaw rate      {:9.3f} deg/s (r' = {:+.4f})\n", m.steadyYawRate * kDegPerRad,
                   m.steadyYawRatePrime);
  s += fmt::format("  drift angle          {:9.2f} deg   (beta = atan2(-v, u) at the origin)\n",
                   m.driftAngle * kDegPerRad);
  s += fmt::format("  speed ratio U_ss/U0  {:9.3f}\n", m.speedRatio);
  s += fmt::format("  heel steady / max    {:+9.2f} / {:+.2f} deg (max at {:.1f} s)\n", m.steadyHeel * kDegPerRad,
                   m.maxHeel * kDegPerRad, m.timeOfMaxHeel);
  s += fmt::format("  depth change / max   {:+9.3f} / {:.3f} m\n", m.depthChange, m.maxDepthExcursion);
  s += fmt::format("  pitch steady / max   {:+9.2f} / {:+.2f} deg\n", m.steadyPitch * kDegPerRad,
                   m.maxPitch * kDegPerRad);
  for (const auto& w : r.warnings) s += "  warning: " + w + "\n";
  return s;
}

std::string zigzagSummary(const ZigzagResult& r) {
  const auto& m = r.metrics;
  const bool h = m.plane == ZigzagPlane::Horizontal;
  std::string s =
      fmt::format("{} zig-zag {:.0f}/{:.0f} ({} / {})\n", h ? "Horizontal" : "Vertical", m.deflection * kDegPerRad,
                  m.switchAngle * kDegPerRad, h ? "rudder" : "stern planes", h ? "heading" : "pitch");
  s += lossLine(r.lossOfControl, "zig-zag");
  if (m.initialTurningTime) s += fmt::format("  initial turning time t_a  {:.2f} s\n", *m.initialTurningTime);
  if (m.period) s += fmt::format("  period (1st to 3rd execute) {:.2f} s\n", *m.period);
  for (std::size_t i = 0; i < m.overshootAngles.size(); ++i)
    s += fmt::format(
        "  overshoot {}: {:.2f} deg, {:.2f} s after the execute{}\n", i + 1, m.overshootAngles[i] * kDegPerRad,
        m.overshootTimes[i],
        i < m.depthOvershoots.size() ? fmt::format(", depth overshoot {:.3f} m", m.depthOvershoots[i]) : "");
  for (const auto& w : r.warnings) s += "  warning: " + w + "\n";
  return s;
}

std::string pullOutSummary(const PullOutResult& r) {
  const auto& m = r.metrics;
  return fmt::format(
      "Pull-out from ±{:.1f} deg rudder\n  yaw rate in the turn      {:+.4f} / {:+.4f} deg/s\n"
      "  residual after release    {:+.4f} / {:+.4f} deg/s\n  {}\n",
      m.rudder * kDegPerRad, m.yawRateBefore[0] * kDegPerRad, m.yawRateBefore[1] * kDegPerRad,
      m.residualYawRate[0] * kDegPerRad, m.residualYawRate[1] * kDegPerRad,
      r.lossOfControl.lost           ? lossLine(r.lossOfControl, "pull-out").substr(2)
      : m.verdict == Verdict::Stable ? std::string("residual yaw rates vanish: straight-line stable")
      : m.verdict == Verdict::Unstable
          ? std::string("residual yaw rates remain: straight-line UNSTABLE (the boat keeps turning with the rudder "
                        "amidships)")
          : fmt::format("no verdict: the yaw rate is still changing at the end of the release (t U/L = {:.1f}); "
                        "lengthen --release-time",
                        m.releaseTimePrime));
}

std::string spiralSummary(const SpiralResult& r) {
  std::string s =
      "Spiral (Dieudonné): steady yaw rate r' = rL/U against rudder\n  rudder_deg   down-branch r'   up-branch r'\n";
  std::map<long, std::pair<double, double>> rows;
  for (const auto& p : r.points) {
    auto& row = rows.try_emplace(std::lround(p.rudder * kDegPerRad * 100), NAN, NAN).first->second;
    (p.branch < 0 ? row.first : row.second) = p.yawRatePrime;
  }
  auto cell = [](double r) { return std::isnan(r) ? fmt::format("{:>12}", "-") : fmt::format("{:+12.4f}", r); };
  for (const auto& [k, v] : rows)
    s += fmt::format("  {:+8.2f}    {}    {}\n", k / 100.0, cell(v.first), cell(v.second));
  if (r.lossOfControl.lost)
    s += lossLine(r.lossOfControl, "spiral");
  else if (!r.settled)
    s +=
        fmt::format("  no verdict: the yaw rate had not settled in every hold (hold t U/L = {:.1f}); lengthen --hold\n",
                    r.holdTimePrime);
  else
    s += r.hysteresis
             ? fmt::format("  hysteresis loop {:.1f} deg wide: straight-line UNSTABLE\n", r.loopWidth * kDegPerRad)
             : std::string("  no hysteresis loop: straight-line stable\n");
  return s;
}

std::string stabilitySummary(const eom::VehicleModel& model, const HorizontalStability& h, const VerticalStability& v,
                             const LinearisedModel& lin) {
  std::string s;
  s += fmt::format("Stability of straight flight: {} ({})\n", model.set().vehicleName, model.set().configuration);
  s += fmt::format("  horizontal: G_h = {:+.6f}  ({})\n", h.Gh, h.Gh > 0 ? "stable" : "UNSTABLE");
  s +=
      fmt::format("    l'_v = N'v/Y'v = {:+.5f}, l'_r = (N'r - m'x'G)/(Y'r - m') = {:+.5f}\n", h.leverSway, h.leverYaw);
  s += fmt::format("    roots s' = {}, {}\n", cplx(h.roots[0]), cplx(h.roots[1]));
  s += fmt::format("  vertical:   G_v = {:+.6f}  ({} without BG)\n", v.Gv, v.Gv > 0 ? "stable" : "UNSTABLE");
  s += fmt::format("    l'_w = -M'w/Z'w = {:+.5f}, l'_q = -(M'q - m'x'G)/(Z'q + m') = {:+.5f}\n", v.leverHeave,
                   v.leverPitch);
  s += fmt::format("    at U = {:.3f} m/s with BG: M'theta = {:+.3e}, roots s' = {}, {}, {}  ({})\n", v.speed, v.Mtheta,
                   cplx(v.roots[0]), cplx(v.roots[1]), cplx(v.roots[2]), v.stable ? "stable" : "UNSTABLE");
  // The verdict with BG over all speeds, by the full Routh–Hurwitz conditions (stability.hpp).
  if (v.criticalSpeed && v.minimumStableSpeed)
    s += fmt::format("    BG keeps the vertical plane stable only between {:.3f} and {:.3f} m/s (Routh-Hurwitz)\n",
                     *v.minimumStableSpeed, *v.criticalSpeed);
  else if (v.criticalSpeed)
    s += fmt::format(
        "    BG keeps the vertical plane stable below U* = {:.3f} m/s (Routh-Hurwitz: a1 > 0 and a2 a1 > a3 a0)\n",
        *v.criticalSpeed);
  else if (v.minimumStableSpeed)
    s +=
        fmt::format("    BG keeps the vertical plane stable above {:.3f} m/s (Routh-Hurwitz)\n", *v.minimumStableSpeed);
  else if (v.stableAtSomeSpeed)
    s += "    BG keeps the vertical plane stable at every speed\n";
  else if (v.a3 > 0 && model.set().mass.cg[2] > model.set().mass.cb[2])
    s += "    BG does not make the vertical plane stable at any speed (Routh-Hurwitz)\n";
  if (v.staticCriticalSpeed && (!v.criticalSpeed || std::abs(*v.staticCriticalSpeed - *v.criticalSpeed) > 1e-9))
    s += fmt::format("    (the static condition a1 > 0 alone would hold below {:.3f} m/s)\n", *v.staticCriticalSpeed);
  if (v.reversalSpeed) s += fmt::format("    stern-plane reversal speed U_c = {:.3f} m/s\n", *v.reversalSpeed);
  s += fmt::format("  linearised 6-DoF at U = {:.3f} m/s, eigenvalues (1/s; prime x L/U; share horizontal/vertical):\n",
                   lin.speed);
  for (std::size_t i = 0; i < lin.eigenvalues.size(); ++i)
    s += fmt::format("    {:>28}   {:>28}   {:4.2f}/{:4.2f}{}\n", cplx(lin.eigenvalues[i]),
                     cplx(lin.eigenvaluesPrime[i]), lin.horizontalShare[i], lin.verticalShare[i],
                     lin.eigenvalues[i].real() > 1e-9 ? "  unstable" : "");
  return s;
}

std::string integratorSummary(const eom::SimulationResult& sim) {
  const auto& st = sim.stats;
  return fmt::format("  integrator: {} steps, {} RHS evaluations, {} Jacobians, {} error-test failures; {}\n", st.steps,
                     st.rhsEvaluations, st.jacobianEvaluations, st.errorTestFailures, sim.status.message);
}

}  // namespace manta::maneuvers
