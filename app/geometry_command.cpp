// geometry: mesh a vehicle file and write its STL, hydrostatics, sectional widths and three views.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "manta/cfd/vehicle_file.hpp"

namespace manta::app {

namespace {

int runGeometry(const std::string& file, int panels, const std::string& stl, bool binary, const std::string& svg,
                const std::string& json, const std::string& sections, int strips) {
  const cfd::VehicleFile vf = cfd::readVehicleFile(file);
  const cfd::MeshOptions opt = panels > 0 ? cfd::MeshOptions::forPanelCount(vf.vehicle, panels) : vf.mesh;
  const cfd::SurfaceMesh mesh = cfd::buildMesh(vf.vehicle, opt);
  const auto q = cfd::checkMesh(mesh);
  const auto h = cfd::meshHydrostatics(mesh);
  const auto hull = cfd::hullIntegrals(*vf.vehicle.hull);
  std::cout << fmt::format("{}: {} ({} appendages)\n", vf.vehicle.name, vf.vehicle.hull->describe(),
                           vf.vehicle.wings.size());
  std::cout << fmt::format("  mesh: {} panels, {} vertices (hull {} x {}, wings {} x 2 x {})\n", mesh.panels.size(),
                           mesh.vertices.size(), opt.hullAxial, opt.hullCircumferential, opt.wingSpanwise,
                           opt.wingChordwise);
  std::cout << fmt::format("  closure max |∮n dS|/S = {:.2e}, smallest panel {:.2e} m², degenerate {}\n",
                           q.maxClosureError, q.minPanelArea, q.degeneratePanels);
  std::cout << fmt::format(
      "  hull (exact profile): volume {:.6f} m³, LCB {:.5f} m aft of nose, wetted area {:.5f} m²\n", hull.volume,
      hull.lcbAftOfNose, hull.wettedArea);
  std::cout << fmt::format("  vehicle (mesh): volume {:.6f} m³, CB ({:.5f}, {:.5f}, {:.5f}) m, wetted area {:.5f} m²\n",
                           h.volume, h.centreOfBuoyancy.x(), h.centreOfBuoyancy.y(), h.centreOfBuoyancy.z(),
                           h.wettedArea);
  if (!stl.empty()) {
    binary ? cfd::writeStlBinary(mesh, stl) : cfd::writeStlAscii(mesh, stl);
    std::cout << "  wrote " << stl << "\n";
  }
  if (!sections.empty()) {
    const auto sec = cfd::sectionalWidths(vf.vehicle, strips);
    std::string csv = "s_aft_of_nose_m,ds_m,h_m,b_m\n";
    for (std::size_t i = 0; i < sec.s.size(); ++i)
      csv += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f}\n", sec.s[i], sec.ds[i], sec.h[i], sec.b[i]);
    manta::writeFileAtomic(sections, csv);
    std::cout << "  wrote " << sections << "\n";
  }
  if (!svg.empty()) {
    manta::writeFileAtomic(svg, cfd::threeViewSvg(mesh, vf.vehicle.name));
    std::cout << "  wrote " << svg << "\n";
  }
  if (!json.empty()) {
    const std::string text = fmt::format(
        "{{\n  \"vehicle\": \"{}\",\n  \"panels\": {},\n  \"closure_error\": {:.6e},\n  \"hull_volume_m3\": {:.9f},\n"
        "  \"hull_lcb_aft_of_nose_m\": {:.9f},\n  \"hull_wetted_area_m2\": {:.9f},\n  \"volume_m3\": {:.9f},\n"
        "  \"centre_of_buoyancy_m\": [{:.9f}, {:.9f}, {:.9f}],\n  \"wetted_area_m2\": {:.9f}\n}}\n",
        vf.vehicle.name, mesh.panels.size(), q.maxClosureError, hull.volume, hull.lcbAftOfNose, hull.wettedArea,
        h.volume, h.centreOfBuoyancy.x(), h.centreOfBuoyancy.y(), h.centreOfBuoyancy.z(), h.wettedArea);
    manta::writeFileAtomic(json, text);
    std::cout << "  wrote " << json << "\n";
  }
  return 0;
}

}  // namespace

void addGeometryCommand(CLI::App& app, Commands& commands) {
  struct Args {
    std::string file, stl, svg, json, sections;
    int panels = 0, strips = 40;
    bool binary = false;
  };
  auto a = std::make_shared<Args>();
  auto* geo = app.add_subcommand("geometry", "mesh a vehicle: STL, panel statistics, hydrostatics, three-view drawing");
  geo->add_option("VEHICLE", a->file, "vehicle TOML file")->required()->check(CLI::ExistingFile);
  geo->add_option("--panels", a->panels, "target panel count (default: the file's [mesh] resolution)")
      ->check(CLI::Range(50, 2000000));
  geo->add_option("--stl", a->stl, "write a triangulated STL [m]");
  geo->add_flag("--binary", a->binary, "binary STL (default ASCII with one named solid per part)");
  geo->add_option("--svg", a->svg, "write a three-view drawing (SVG)");
  geo->add_option("--json", a->json, "write hydrostatics and mesh statistics (JSON)");
  geo->add_option("--sections", a->sections, "write the cross-flow sectional widths h(s), b(s) (CSV)");
  geo->add_option("--strips", a->strips, "number of equal strips for --sections")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  commands.push_back(
      {geo,
       [a] { return runGeometry(a->file, a->panels, a->stl, a->binary, a->svg, a->json, a->sections, a->strips); }});
}

}  // namespace manta::app
