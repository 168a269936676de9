#include "manta/pipeline/campaign.hpp"

#include <fmt/format.h>

#include <string_view>

#include "manta/common/files.hpp"

namespace manta::pipeline {

namespace {
// "name=value" for each setting an options struct lists, space-separated; doubles in their
// shortest round-trip form, so two keys are equal exactly when the settings are.
struct KeyWriter {
  std::string key;
  void operator()(std::string_view name, bool v) { add(name, v ? "true" : "false"); }
  void operator()(std::string_view name, std::string_view v) { add(name, std::string(v)); }
  void operator()(std::string_view name, int v) { add(name, fmt::format("{}", v)); }
  void operator()(std::string_view name, long v) { add(name, fmt::format("{}", v)); }
  void operator()(std::string_view name, double v) { add(name, fmt::format("{}", v)); }
  void add(std::string_view name, const std::string& value) {
    if (!key.empty() && key.back() != ' ') key += ' ';  // piecewise: GCC 12 misreports "" + string (-Wrestrict)
    key += name;
    key += '=';
    key += value;
  }
};
}  // namespace

std::string campaignSettings(const cfd::PanelCaptiveOptions& options, const cfd::CaptiveReference& reference) {
  KeyWriter w;
  w.key = fmt::format("panel r{}; ", cfd::kPanelModelRevision);
  options.forEachSetting(w);
  w.key += "; ";
  reference.forEachSetting(w);
  return w.key;
}

std::string campaignSettings(const cfd::OpenFoamOptions& options, int stlPanels,
                             const cfd::CaptiveReference& reference) {
  KeyWriter w;
  w.key = "openfoam v1912; ";
  options.forEachSetting(w);
  w(std::string_view("stl_panels"), stlPanels);
  w.key += "; ";
  reference.forEachSetting(w);
  return w.key;
}

std::string vehicleFingerprint(const std::filesystem::path& vehicleFile) {
  return coefficients::fingerprint(manta::readTextFile(vehicleFile));
}

std::string CampaignIdentity::key() const {
  std::string text = geometryHash;
  for (const auto* part : {&solver, &settings}) {
    text += '|';
    text += *part;
  }
  return coefficients::fingerprint(text);
}

CampaignIdentity panelIdentity(const std::string& geometryHash, const cfd::VehicleFile& vf,
                               const cfd::PanelCaptiveOptions& options) {
  return {vf.vehicle.name, geometryHash, "panel", campaignSettings(options, vf.reference)};
}

CampaignIdentity foamIdentity(const std::string& geometryHash, const cfd::VehicleFile& vf,
                              const cfd::OpenFoamOptions& options, int stlPanels) {
  return {vf.vehicle.name, geometryHash, "openfoam", campaignSettings(options, stlPanels, vf.reference)};
}

cfd::CaptiveStore captiveStore(coefficients::Database* db, const CampaignIdentity& id) {
  cfd::CaptiveStore store;
  store.database = db;
  if (db) store.campaign = db->campaign(id.vehicle, id.geometryHash, id.solver, id.settings);
  store.key = id.key();
  return store;
}

namespace {
class StoredSolver final : public cfd::CaptiveSolver {
 public:
  StoredSolver(std::unique_ptr<cfd::CaptiveSolver> inner, cfd::CaptiveStore store)
      : inner_(std::move(inner)), store_(std::move(store)) {}
  std::string name() const override { return inner_->name(); }
  coefficients::CaptiveRun run(const coefficients::CaptiveCondition& c) override {
    if (auto stored = store_.database->findRun(store_.campaign, c)) {
      stored->condition = c;
      stored->solver = name();
      return *stored;
    }
    auto r = inner_->run(c);
    if (r.loads.allFinite() && r.prime.allFinite()) store_.database->insertRun(store_.campaign, r);
    return r;
  }
  std::optional<Eigen::Matrix<double, 6, 6>> addedMass() override {
    if (const auto a = stored()) return a->matrix;
    const auto M = inner_->addedMass();
    if (M) store_.database->storeAddedMass(store_.campaign, {inner_->size(), *M});
    return M;
  }
  int size() override {
    if (const auto a = stored()) return a->panels;
    return inner_->size();
  }
  void setMessageHandler(MessageHandler handler) override { inner_->setMessageHandler(std::move(handler)); }

 private:
  std::optional<coefficients::Database::StoredAddedMass> stored() {
    if (!cache_) cache_ = store_.database->addedMass(store_.campaign);
    return cache_;
  }
  std::unique_ptr<cfd::CaptiveSolver> inner_;
  cfd::CaptiveStore store_;
  std::optional<coefficients::Database::StoredAddedMass> cache_;
};
}  // namespace

std::unique_ptr<cfd::CaptiveSolver> storedSolver(std::unique_ptr<cfd::CaptiveSolver> solver,
                                                 const cfd::CaptiveStore& store) {
  if (!store.database) return solver;
  return std::make_unique<StoredSolver>(std::move(solver), store);
}

void requireUndeflected(const std::filesystem::path& file, const cfd::VehicleFile& vf) {
  for (const auto& w : vf.vehicle.wings) {
    if (!w.deflected()) continue;
    const char* key = w.control == cfd::ControlKind::Rudder || (w.control == cfd::ControlKind::XTail && w.deflection)
                          ? "controls.rudder_deg"
                      : w.control == cfd::ControlKind::SternPlanes || w.control == cfd::ControlKind::XTail
                          ? "controls.stern_planes_deg"
                          : "controls.bow_planes_deg";
    throw manta::InputError(
        file.string(), key,
        "captive tests set the deflections themselves: leave [controls] at 0 and give deflections in the test "
        "matrix (--matrix, keys rudder_deg / stern_planes_deg / bow_planes_deg, combinable with drift_deg or "
        "incidence_deg)");
  }
}

}  // namespace manta::pipeline
