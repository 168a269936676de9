// Geometry: vehicles from a file or from TOML text, surface meshes as numpy arrays,
// hydrostatics, sectional widths, STL and three-view drawings.
#include "bindings.hpp"
#include "manta/cfd/mesh.hpp"
#include "manta/common/files.hpp"

namespace manta::python {

namespace {

py::dict referenceDict(const cfd::CaptiveReference& r) {
  py::dict d;
  d["rho"] = r.rho;
  d["nu"] = r.nu;
  d["length"] = r.length;
  d["origin_aft_of_nose"] = r.originAftOfNose;
  return d;
}

cfd::MeshOptions meshOptions(const Vehicle& v, int panels) {
  return panels > 0 ? cfd::MeshOptions::forPanelCount(v.file.vehicle, panels) : v.file.mesh;
}

}  // namespace

void bindGeometry(py::module_& m) {
  py::class_<cfd::SurfaceMesh>(m, "Mesh", "A surface mesh of quadrilateral panels (geometry frame, metres).")
      .def_property_readonly(
          "vertices",
          [](const cfd::SurfaceMesh& s) {
            py::array_t<double> a({py::ssize_t(s.vertices.size()), py::ssize_t(3)});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.vertices.size(); ++i)
              for (int k = 0; k < 3; ++k) v(py::ssize_t(i), k) = s.vertices[i][k];
            return a;
          },
          "N × 3 vertex coordinates [m]")
      .def_property_readonly(
          "panels",
          [](const cfd::SurfaceMesh& s) {
            py::array_t<int> a({py::ssize_t(s.panels.size()), py::ssize_t(4)});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.panels.size(); ++i)
              for (int k = 0; k < 4; ++k) v(py::ssize_t(i), k) = s.panels[i][k];
            return a;
          },
          "M × 4 vertex indices per panel (counter-clockwise seen from outside)")
      .def_property_readonly(
          "parts",
          [](const cfd::SurfaceMesh& s) {
            py::list out;
            for (const auto& p : s.parts) out.append(py::make_tuple(p.name, p.firstPanel, p.panelCount));
            return out;
          },
          "[(name, first panel, panel count)] of the hull and each appendage part")
      .def("__len__", [](const cfd::SurfaceMesh& s) { return s.panels.size(); })
      .def(
          "hydrostatics",
          [](const cfd::SurfaceMesh& s) {
            const auto h = cfd::meshHydrostatics(s);
            py::dict d;
            d["volume"] = h.volume;
            d["centre_of_buoyancy"] = h.centreOfBuoyancy;
            d["wetted_area"] = h.wettedArea;
            return d;
          },
          "volume [m³], centre of buoyancy [m] (geometry frame), wetted area [m²]")
      .def("quality",
           [](const cfd::SurfaceMesh& s) {
             const auto q = cfd::checkMesh(s);
             py::dict d;
             d["max_closure_error"] = q.maxClosureError;
             d["min_volume"] = q.minVolume;
             d["min_panel_area"] = q.minPanelArea;
             d["degenerate_panels"] = q.degeneratePanels;
             d["open_edges"] = q.openEdges;
             return d;
           })
      .def(
          "write_stl",
          [](const cfd::SurfaceMesh& s, const std::filesystem::path& p, bool binary) {
            binary ? cfd::writeStlBinary(s, p) : cfd::writeStlAscii(s, p);
          },
          py::arg("path"), py::arg("binary") = false)
      .def("three_view_svg", &cfd::threeViewSvg, py::arg("title") = "", "A three-view drawing (SVG text).");

  py::class_<Vehicle>(m, "Vehicle", "A vehicle file: geometry, mesh resolution, reference, simulation settings.")
      .def_property_readonly("name", [](const Vehicle& v) { return v.file.vehicle.name; })
      .def_property_readonly("path", [](const Vehicle& v) { return v.path; })
      .def_property_readonly(
          "reference", [](const Vehicle& v) { return referenceDict(v.file.reference); },
          "rho [kg/m³], nu [m²/s], length [m], origin [m aft of the nose]")
      .def_property_readonly("appendages",
                             [](const Vehicle& v) {
                               py::list out;
                               for (const auto& w : v.file.vehicle.wings) out.append(w.name);
                               for (const auto& r : v.file.vehicle.rings) out.append(r.name);
                               return out;
                             })
      .def_property_readonly("hull", [](const Vehicle& v) { return v.file.vehicle.hull->describe(); })
      .def_property_readonly("base_set", [](const Vehicle& v) { return v.file.simulation.baseSet; })
      .def_property_readonly("reference_set", [](const Vehicle& v) { return v.file.simulation.referenceSet; })
      .def(
          "mesh", [](const Vehicle& v, int panels) { return cfd::buildMesh(v.file.vehicle, meshOptions(v, panels)); },
          py::arg("panels") = 0, "The surface mesh (about `panels` panels; 0: the file's [mesh]).")
      .def(
          "hull_integrals",
          [](const Vehicle& v) {
            const auto h = cfd::hullIntegrals(*v.file.vehicle.hull);
            py::dict d;
            d["volume"] = h.volume;
            d["lcb_aft_of_nose"] = h.lcbAftOfNose;
            d["wetted_area"] = h.wettedArea;
            return d;
          },
          "exact profile integrals of the hull alone: volume [m³], LCB [m aft of the nose], wetted area [m²]")
      .def(
          "sections",
          [](const Vehicle& v, int strips) {
            const auto s = cfd::sectionalWidths(v.file.vehicle, strips);
            py::dict d;
            d["s"] = py::array(py::cast(s.s));
            d["ds"] = py::array(py::cast(s.ds));
            d["h"] = py::array(py::cast(s.h));
            d["b"] = py::array(py::cast(s.b));
            return d;
          },
          py::arg("strips") = 40, "cross-flow sectional widths h(s), b(s) [m] of equal strips nose to tail")
      .def("__repr__", [](const Vehicle& v) {
        return "<Vehicle '" + v.file.vehicle.name + "' (" + std::to_string(v.file.vehicle.wings.size()) +
               " appendages)>";
      });
  m.def(
      "read_vehicle",
      [](const std::filesystem::path& p) {
        Vehicle v{cfd::readVehicleFile(p), p, readTextFile(p)};
        return v;
      },
      py::arg("path"), "Reads a vehicle file (TOML; docs/geometry.md).");
  m.def(
      "vehicle_from_toml",
      [](const std::string& text, const std::filesystem::path& path) {
        return Vehicle{cfd::parseVehicleFile(text, path), path, text};
      },
      py::arg("text"), py::arg("path") = "vehicle.toml",
      "A vehicle from the text of a vehicle file (built from parameters); relative paths resolve from `path`.");
}

}  // namespace manta::python
