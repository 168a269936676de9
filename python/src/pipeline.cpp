// The pipeline as calls: the whole run on a vehicle file and the report.
#include "bindings.hpp"
#include "manta/pipeline/identify.hpp"
#include "manta/pipeline/report.hpp"
#include "manta/pipeline/run.hpp"

namespace manta::python {

// Optional paths: None, not "" (which pathlib turns into ".").
using OptionalPath = std::optional<std::filesystem::path>;

void bindPipeline(py::module_& m) {
  py::class_<pipeline::RunSummary>(m, "RunSummary", "What manta.run did and where its outputs are.")
      .def_readonly("out_dir", &pipeline::RunSummary::outDir)
      .def_readonly("database", &pipeline::RunSummary::database)
      .def_readonly("captive_csv", &pipeline::RunSummary::captiveCsv)
      .def_readonly("fits_json", &pipeline::RunSummary::fitsJson)
      .def_readonly("set_file", &pipeline::RunSummary::setFile)
      .def_readonly("batch", &pipeline::RunSummary::batch)
      .def_readonly("fitted", &pipeline::RunSummary::fitted)
      .def_readonly("set", &pipeline::RunSummary::set)
      .def_readonly("maneuvers_ok", &pipeline::RunSummary::maneuversOk)
      .def_readonly("wall_time", &pipeline::RunSummary::wallTime, "[s]");
  m.def(
      "run",
      [](const std::filesystem::path& vehicleFile, const OptionalPath& out, const OptionalPath& database, int panels,
         const cfd::PanelCaptiveOptions& options, const py::object& progress) {
        pipeline::RunOptions o;
        o.vehicleFile = vehicleFile;
        o.outDir = out.value_or(std::filesystem::path());
        o.database = database.value_or(std::filesystem::path());
        o.panels = panels;
        o.captive = options;
        o.messages = messageHandler(progress);
        py::gil_scoped_release release;
        return pipeline::run(o);
      },
      py::arg("vehicle_file"), py::arg("out") = py::none(), py::arg("database") = py::none(), py::arg("panels") = 4000,
      py::arg("options") = cfd::PanelCaptiveOptions{}, py::arg("progress") = py::none(),
      "The whole pipeline (manta run): captive tests through the database, fits, coefficient set, stability and "
      "the turning circle; progress(level, text, done, total) gets every message.");
  m.def(
      "report",
      [](const std::filesystem::path& input, const std::filesystem::path& out, const OptionalPath& database,
         const OptionalPath& reference, const std::vector<std::filesystem::path>& compare,
         const std::vector<double>& rudders, double speed, int panels, const cfd::PanelCaptiveOptions& options,
         bool render, const py::object& progress) {
        pipeline::ReportOptions o;
        o.input = input;
        o.outDir = out;
        o.database = database.value_or(std::filesystem::path());
        o.referenceSet = reference.value_or(std::filesystem::path());
        o.compare = compare;
        o.ruddersDeg = rudders;
        o.speed = speed;
        o.panels = panels;
        o.captive = options;
        o.render = render;
        o.messages = messageHandler(progress);
        pipeline::ReportSummary s;
        {
          py::gil_scoped_release release;
          s = pipeline::makeReport(o);
        }
        py::dict d;
        d["html"] = s.html;
        d["manifest"] = s.manifest;
        d["ok"] = s.maneuversOk;
        return d;
      },
      py::arg("input"), py::arg("out"), py::arg("database") = py::none(), py::arg("reference") = py::none(),
      py::arg("compare") = std::vector<std::filesystem::path>{},
      py::arg("rudders_deg") = std::vector<double>{10, 20, 30}, py::arg("speed") = 0.0, py::arg("panels") = 4000,
      py::arg("options") = cfd::PanelCaptiveOptions{}, py::arg("render") = true, py::arg("progress") = py::none(),
      "The HTML report (manta report) of a vehicle file (the pipeline runs first) or a coefficient set.");
  m.def(
      "identify",
      [](const std::filesystem::path& set, const std::vector<std::filesystem::path>& trajectories,
         const std::vector<std::string>& free, const std::filesystem::path& out,
         const std::map<std::string, double>& sigma, const std::vector<std::string>& channels, double segment,
         bool priors, double priorSpread, const std::string& loss, bool suggest, bool plots,
         const py::object& progress) {
        pipeline::IdentifyOptions o;
        o.setFile = set;
        o.trajectories = trajectories;
        o.read.sigma = sigma;
        o.read.channels = channels;
        o.outDir = out;
        o.plots = plots;
        o.messages = messageHandler(progress);
        auto& io = o.identification;
        io.free = free;
        io.segmentDuration = segment;
        io.priors = priors;
        io.priorSpread = priorSpread;
        const auto lossKind = enumFromName(maneuvers::kIdentificationLossNames, loss);
        if (!lossKind)
          throw std::invalid_argument("identify: loss must be huber, cauchy or none, got \"" + loss + "\"");
        io.loss = *lossKind;
        io.suggestManeuvers = suggest;
        pipeline::IdentifySummary s;
        {
          py::gil_scoped_release release;
          s = pipeline::identifyFromTrials(o);
        }
        const auto& r = s.result;
        py::list coefficients;
        for (const auto& c : r.coefficients) {
          py::dict d;
          d["key"] = c.key;
          d["initial"] = c.initial;
          d["estimate"] = c.estimate;
          d["standard_error"] = c.standardError;
          d["data_standard_error"] = c.dataStandardError;
          d["prior_sd"] = c.priorSd;
          d["changed"] = c.changed;
          coefficients.append(d);
        }
        py::list inseparable;
        for (const auto& p : r.inseparable) {
          py::dict d;
          d["a"] = p.a;
          d["b"] = p.b;
          d["correlation"] = p.correlation;
          d["separating_maneuver"] = p.maneuver;
          d["correlation_with_it"] = p.correlationWith;
          inseparable.append(d);
        }
        py::dict d;
        d["set_file"] = s.setFile;
        d["report"] = s.report;
        d["set"] = r.set;
        d["coefficients"] = coefficients;
        d["covariance"] = r.covariance;
        d["correlation"] = r.correlation;
        d["data_correlation"] = r.dataCorrelation;
        d["information_condition"] = r.informationCondition;
        d["inseparable"] = inseparable;
        d["statements"] = r.statements;
        d["chi2_per_dof"] = r.summary.chiSquarePerDof;
        d["converged"] = r.summary.converged;
        d["iterations"] = r.summary.iterations;
        return d;
      },
      py::arg("set"), py::arg("trajectories"), py::arg("free"), py::arg("out"),
      py::arg("sigma") = std::map<std::string, double>{}, py::arg("channels") = std::vector<std::string>{},
      py::arg("segment") = 10.0, py::arg("priors") = true, py::arg("prior_spread") = 0.5, py::arg("loss") = "huber",
      py::arg("suggest") = true, py::arg("plots") = false, py::arg("progress") = py::none(),
      "Coefficients from free-running trials (manta identify, docs/identification.md): the trial CSVs, the keys "
      "to estimate, noise levels by column (over the files' own), the channels to use (default all); writes OUT and "
      "returns the estimates, their "
      "covariance and correlations, and the identifiability statements.");
}

}  // namespace manta::python
