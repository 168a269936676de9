// The pipeline as calls: the whole run on a vehicle file and the report.
#include "bindings.hpp"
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
}

}  // namespace manta::python
