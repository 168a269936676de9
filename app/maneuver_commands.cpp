// turn, zigzag, spiral, pullout, stability (options on the command line) and simulate (a TOML
// case file): each builds a maneuver case and runs it (pipeline/maneuver_case.hpp).
#include <memory>

#include "commands.hpp"
#include "manta/coefficients/coefficient_set.hpp"
#include "manta/pipeline/maneuver_case.hpp"

namespace manta::app {

namespace {

using pipeline::Case;
using pipeline::ManeuverType;

// Options shared by the maneuver subcommands.
struct ManeuverArgs {
  std::string set;
  double speed = 0;
  std::string out;
  double duration = 600, approach = 0, sample = 0.5, rtol = 1e-7, atol = 1e-8;
  std::string method = "bdf";
  std::string planes = "depth-keeping";
  // The maneuver's own parameters (each subcommand exposes its own).
  double rudder = 20, switchAngle = 20, step = 2, hold = 120, turnTime = 300, releaseTime = 300;
  int executes = 4;
  std::string plane = "horizontal";
};

void addCommon(CLI::App* sub, ManeuverArgs& a) {
  sub->add_option("SET", a.set, "coefficient-set JSON file")->required()->check(CLI::ExistingFile);
  sub->add_option("--speed", a.speed, "approach speed U0 [m/s] (default: the set's reference speed)")->check(Positive);
  sub->add_option("--out", a.out, "folder for the CSV/JSON outputs");
  sub->add_option("--duration", a.duration, "simulated time after execute [s]")->check(Positive)->capture_default_str();
  sub->add_option("--approach", a.approach, "straight approach before execute [s]")
      ->check(NonNegative)
      ->capture_default_str();
  sub->add_option("--sample", a.sample, "output interval [s]")->check(Positive)->capture_default_str();
  sub->add_option("--rtol", a.rtol, "CVODE relative tolerance")
      ->check(Finite & CLI::Range(1e-14, 0.1))
      ->capture_default_str();
  sub->add_option("--atol", a.atol, "CVODE absolute tolerance (scaled per state)")
      ->check(Positive)
      ->capture_default_str();
  sub->add_option("--method", a.method, "integrator: bdf (dense Newton) or adams (fixed point)")
      ->check(CLI::IsMember(enumNames(eom::kIntegrationMethodNames)))
      ->capture_default_str();
  sub->add_option("--planes", a.planes, "stern planes: depth-keeping (PD controller) or fixed")
      ->check(CLI::IsMember({"depth-keeping", "fixed"}))
      ->capture_default_str();
}

Case toCase(const ManeuverArgs& a, ManeuverType type) {
  Case c;
  c.coefficientSet = a.set;
  c.type = type;
  c.options.speed = a.speed;
  if (c.options.speed <= 0) c.options.speed = coefficients::readCoefficientSet(a.set).reference.speed;
  c.options.duration = a.duration;
  c.options.approachTime = a.approach;
  c.options.sampleInterval = a.sample;
  c.options.integrator.relativeTolerance = a.rtol;
  c.options.integrator.absoluteTolerance = a.atol;
  c.options.integrator.method = *eom::integrationMethodFromString(a.method);
  c.options.depthKeeping.enabled = a.planes == "depth-keeping";
  c.outDir = a.out;
  c.rudderDeg = a.rudder;
  c.switchDeg = a.switchAngle;
  c.executes = a.executes;
  c.stepDeg = a.step;
  c.holdTime = a.hold;
  c.turnTime = a.turnTime;
  c.releaseTime = a.releaseTime;
  return c;
}

int runOnConsole(const Case& c) { return pipeline::runCase(c, consoleMessages()) ? 0 : 1; }

}  // namespace

void addManeuverCommands(CLI::App& app, Commands& commands) {
  auto add = [&](const char* name, const char* help, auto type) {
    auto a = std::make_shared<ManeuverArgs>();
    auto* sub = app.add_subcommand(name, help);
    addCommon(sub, *a);
    commands.push_back({sub, [a, type] { return runOnConsole(toCase(*a, type(*a))); }});
    return std::make_pair(sub, a);
  };
  {
    auto [sub, a] = add("turn", "turning circle: advance, transfer, tactical and steady diameter, ...",
                        [](const ManeuverArgs&) { return ManeuverType::Turn; });
    sub->add_option("--rudder", a->rudder, "rudder angle [deg], + = trailing edge to port")
        ->check(Finite & CLI::Range(-90.0, 90.0))
        ->capture_default_str();
  }
  {
    auto [sub, a] = add("zigzag", "zig-zag maneuver (horizontal δr/ψ or vertical δs/θ)", [](const ManeuverArgs& x) {
      return x.plane == "horizontal" ? ManeuverType::Zigzag : ManeuverType::VerticalZigzag;
    });
    sub->add_option("--rudder,--deflection", a->rudder, "deflection [deg]")
        ->check(Finite & CLI::Range(-90.0, 90.0))
        ->capture_default_str();
    sub->add_option("--switch", a->switchAngle, "switching heading (or pitch) change [deg], in (0, 90]")
        ->check(Finite & CLI::Range(1e-3, 90.0))
        ->capture_default_str();
    sub->add_option("--executes", a->executes, "number of executes before stopping")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    sub->add_option("--plane", a->plane, "horizontal or vertical")
        ->check(CLI::IsMember({"horizontal", "vertical"}))
        ->capture_default_str();
  }
  {
    auto [sub, a] = add("spiral", "Dieudonné spiral: steady yaw rate against rudder, both branches",
                        [](const ManeuverArgs&) { return ManeuverType::Spiral; });
    sub->add_option("--max-rudder", a->rudder, "largest rudder angle [deg]")
        ->check(Finite & CLI::Range(1e-3, 90.0))
        ->capture_default_str();
    sub->add_option("--step", a->step, "rudder step [deg]")
        ->check(Finite & CLI::Range(1e-3, 90.0))
        ->capture_default_str();
    sub->add_option("--hold", a->hold, "time held at each angle [s]")->check(Positive)->capture_default_str();
  }
  {
    auto [sub, a] = add("pullout", "pull-out maneuver from port and starboard turns",
                        [](const ManeuverArgs&) { return ManeuverType::PullOut; });
    sub->add_option("--rudder", a->rudder, "rudder angle of the turn [deg]")
        ->check(Finite & CLI::Range(-90.0, 90.0))
        ->capture_default_str();
    sub->add_option("--turn-time", a->turnTime, "time in the turn [s]")->check(Positive)->capture_default_str();
    sub->add_option("--release-time", a->releaseTime, "time after the rudder is centred [s]")
        ->check(Positive)
        ->capture_default_str();
  }
  add("stability", "G_h, G_v, lever arms, eigenvalues, critical speeds",
      [](const ManeuverArgs&) { return ManeuverType::Stability; });
  auto caseFile = std::make_shared<std::string>();
  auto* sim = app.add_subcommand("simulate", "run a maneuver described in a TOML case file");
  sim->add_option("CASE", *caseFile, "TOML case file")->required()->check(CLI::ExistingFile);
  commands.push_back({sim, [caseFile] { return runOnConsole(pipeline::readCase(*caseFile)); }});
}

}  // namespace manta::app
