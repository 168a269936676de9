#include "manta/cfd/panel_method.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace manta::cfd {

namespace {
constexpr double kFourPi = 4.0 * M_PI;
}

TriangleInfluence triangleInfluence(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  TriangleInfluence out;
  Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.norm();
  if (area2 == 0) return out;
  n /= area2;
  const Eigen::Vector3d R1 = a - p, R2 = b - p, R3 = c - p;
  const double r1 = R1.norm(), r2 = R2.norm(), r3 = R3.norm();
  // Solid angle of the triangle seen from p (Van Oosterom & Strackee 1983), positive when p
  // is on the −n side; ∫ (Q − p)·n / r³ dS equals it, so the doublet influence is −Ω/4π.
  const double num = R1.dot(R2.cross(R3));
  const double den = r1 * r2 * r3 + R1.dot(R2) * r3 + R1.dot(R3) * r2 + R2.dot(R3) * r1;
  const double omega = 2.0 * std::atan2(num, den);
  out.doublet = -omega / kFourPi;
  // ∫ dS / r over a flat polygon: Σ_edges d_e ln((Ra + Rb + l)/(Ra + Rb − l)) − |h| |Ω|,
  // d_e the in-plane distance from the foot of p to edge e, positive inside (Newman 1986).
  const double h = (p - a).dot(n);
  const Eigen::Vector3d* v[3] = {&a, &b, &c};
  const double r[3] = {r1, r2, r3};
  double sum = 0;
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector3d& va = *v[e];
    const Eigen::Vector3d& vb = *v[(e + 1) % 3];
    const Eigen::Vector3d edge = vb - va;
    const double l = edge.norm();
    if (l == 0) continue;
    const Eigen::Vector3d m = (edge / l).cross(n);  // outward in-plane normal of the edge
    const double d = (va - p).dot(m);
    const double s = r[e] + r[(e + 1) % 3];
    if (s - l > 1e-14 * s) sum += d * std::log((s + l) / (s - l));
  }
  out.source = (sum - std::abs(h) * std::abs(omega)) / kFourPi;
  return out;
}

// LAPACK's LU (OpenBLAS, linked explicitly: about twice Eigen's blocked LU on this hardware, and
// its threads fall back to one core's speed under load where Eigen's OpenMP LU got slower).
extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv,
             double* b, const int* ldb, int* info, std::size_t transLength);
}

namespace {
// Asks the kernel for transparent huge pages (2 MiB) under a freshly allocated, untouched dense
// matrix. A 4,400-panel influence matrix is 155 MB: 38,000 first-touch page faults of 4 KiB
// each, which cost about a quarter of the assembly on a virtual machine, against 74 of 2 MiB.
// Only the 2 MiB-aligned interior is advised (madvise needs page alignment; glibc serves such
// sizes by mmap, so the range belongs to this allocation alone). Where huge pages are off
// (transparent_hugepage "never") or on another OS this does nothing.
void adviseHugePages(Eigen::MatrixXd& m) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(m.data());
  const auto end = begin + std::uintptr_t(m.size()) * sizeof(double);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = end & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)m;
#endif
}

// A dense LU factorisation held in place: the matrix's own storage becomes the factors, so
// factorising needs no second N × N copy.
class DenseLu {
 public:
  void compute(Eigen::MatrixXd&& A) {
    lu_ = std::move(A);
    const int n = int(lu_.rows());
    pivots_.resize(n);
    int info = 0;
    if (n > 0) dgetrf_(&n, &n, lu_.data(), &n, pivots_.data(), &info);
    if (info != 0)
      throw std::runtime_error(
          fmt::format("panel method: the influence matrix is singular (LAPACK dgetrf, info {})", info));
  }
  Eigen::MatrixXd solve(Eigen::MatrixXd b) const {
    const int n = int(lu_.rows()), nrhs = int(b.cols());
    int info = 0;
    if (n > 0 && nrhs > 0) dgetrs_("N", &n, &nrhs, lu_.data(), &n, pivots_.data(), b.data(), &n, &info, 1);
    return b;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    Eigen::MatrixXd x = b;
    return solve(std::move(x)).col(0);
  }

 private:
  Eigen::MatrixXd lu_;
  std::vector<int> pivots_;
};
}  // namespace

struct PanelSolver::Impl {
  SurfaceMesh mesh;         // a copy: the solver outlives the caller's mesh
  std::vector<int> panels;  // mesh panel indices used (wetted parts)
  std::vector<Eigen::Vector3d> centroid, normal;
  std::vector<double> area;
  Eigen::MatrixXd S;  // source influence
  DenseLu lu;         // the influence matrix with the Kutta wakes, A = A_body − U K
  // Solves with the matrix without the wakes, A_body = A + U K (U = wakeBase, K: φ ↦ Δφ at the
  // trailing edges), by Woodbury on the one factorisation: A_body⁻¹ b = x − Z_b C_b⁻¹ K x with
  // x = A⁻¹ b, Z_b = A⁻¹ U (m solves) and C_b = I + K Z_b, made on first use (added masses and
  // reduced circulation).
  // The potentials of the six unit motions (u, v, w, p, q, r about `basisOrigin`) with the
  // body-axis Kutta wakes (kuttaBasis) and without wakes (bodyBasis: the radiation potentials
  // of the added masses), and the body-only response to unit wake strengths (bodyWakeResponse
  // = A_body⁻¹ U). σ is linear in the motion, σ_i = n_i·V + ((c_i − o) × n_i)·Ω, so a run
  // with the panels' own normals and body-axis wakes costs O(N) instead of two N² solves.
  mutable std::mutex basisMutex;
  mutable bool haveBasis = false;
  mutable Eigen::Vector3d basisOrigin = Eigen::Vector3d::Zero();
  mutable Eigen::MatrixXd kuttaBasis, bodyBasis, bodyWakeResponse;
  Eigen::MatrixXd generalisedNormals(const Eigen::Vector3d& origin) const {
    const int N = int(normal.size());
    Eigen::MatrixXd Ngen(N, 6);  // (n, (c − o) × n)
    for (int i = 0; i < N; ++i) {
      Ngen.block<1, 3>(i, 0) = normal[i].transpose();
      Ngen.block<1, 3>(i, 3) = (centroid[i] - origin).cross(normal[i]).transpose();
    }
    return Ngen;
  }
  void ensureBasis(const Eigen::Vector3d& origin) const {
    std::lock_guard<std::mutex> lock(basisMutex);
    if (haveBasis && basisOrigin == origin) return;
    const Eigen::MatrixXd rhs = -(S * generalisedNormals(origin));
    kuttaBasis = lu.solve(Eigen::MatrixXd(rhs));
    bodyBasis = solveBodyOnly(rhs);
    if (bodyWakeResponse.cols() != int(wakes.size())) bodyWakeResponse = solveBodyOnly(wakeBase);
    basisOrigin = origin;
    haveBasis = true;
  }
  mutable Eigen::MatrixXd bodyZ;
  mutable Eigen::PartialPivLU<Eigen::MatrixXd> bodyCapacitance;
  mutable std::once_flag bodyOnlyReady;
  Eigen::MatrixXd solveBodyOnly(const Eigen::MatrixXd& b) const { return bodyOnlyFrom(lu.solve(Eigen::MatrixXd(b))); }
  // solveBodyOnly(b) from x = A⁻¹ b, already known (Woodbury only, no solve).
  Eigen::MatrixXd bodyOnlyFrom(Eigen::MatrixXd x) const {
    const int m = int(wakes.size());
    if (m == 0) return x;
    ensureBodyZ();
    Eigen::MatrixXd kx(m, x.cols());
    for (int j = 0; j < m; ++j) kx.row(j) = x.row(wakes[j].upper) - x.row(wakes[j].lower);
    return x - bodyZ * bodyCapacitance.solve(kx);
  }
  void ensureBodyZ() const {
    const int m = int(wakes.size());
    std::call_once(bodyOnlyReady, [&] {
      bodyZ = lu.solve(Eigen::MatrixXd(wakeBase));
      Eigen::MatrixXd C = Eigen::MatrixXd::Identity(m, m);
      for (int j = 0; j < m; ++j) C.row(j) += bodyZ.row(wakes[j].upper) - bodyZ.row(wakes[j].lower);
      bodyCapacitance.compute(C);
    });
  }
  // The Kutta potential with a deflected boundary condition (control surfaces' normals turned,
  // the panels in place): σ' = σ + Δσ with Δσ nonzero only on the deflected panels D, so
  // φ = Φ (V, Ω) + A⁻¹(−S_D Δσ_D): one solve and an N × |D| product instead of the N × N one.
  Eigen::VectorXd deflectedKutta(const std::vector<Eigen::Vector3d>& n, const Eigen::VectorXd& sigma,
                                 const Eigen::Matrix<double, 6, 1>& motion, const Eigen::Vector3d& origin) const {
    ensureBasis(origin);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(S.rows());
    const Eigen::Vector3d V = motion.head<3>(), Omega = motion.tail<3>();
    for (int i = 0; i < int(n.size()); ++i)
      if (n[i] != normal[i]) rhs -= S.col(i) * (sigma[i] - normal[i].dot(V + Omega.cross(centroid[i] - origin)));
    return kuttaBasis * motion + lu.solve(rhs);
  }
  // Least-squares surface-gradient operators: for each panel its neighbours and the 3×k
  // matrix mapping neighbour differences (φ_k − φ_i) to the tangential gradient.
  std::vector<std::vector<int>> neighbours;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> gradient;
  // Wake strips: the TE segment (a, b), its upper normal and the solver indices of the
  // upper and lower TE panels.
  struct Wake {
    Eigen::Vector3d a, b, normal;
    int upper, lower;
    int sheet;  // index of the trailing edge (one wing's sheet of strips)
    // The strip's edges along the body axis when they are not straight lines aft (empty: a
    // to a + 50 L x̂ and b likewise). A strip that runs into another lifting surface ends on its
    // leading edge (`absorbed`): that surface takes the circulation on through its own Kutta
    // condition and wake; a free piece beside it is held clear of its tip (see AftRay).
    bool absorbed = false;
    std::vector<Eigen::Vector3d> pathA, pathB;
  };
  class AftRay;
  std::vector<Wake> wakes;
  WakeModel wakeModel = WakeModel::BodyAxis;
  double extent = 1;         // diagonal of the body's bounding box [m]
  Eigen::MatrixXd wakeBase;  // N × m: doublet influence of each body-axis wake strip (unit Δφ)
  // Hull of revolution about the x axis as stations (x, radius), sorted by x, for keeping
  // traced wakes out of the hull.
  std::vector<double> hullX, hullR;

  // Doublet influence at every collocation point of a unit-strength strip whose edges are the
  // polylines a and b (quads (a_k, b_k, b_k+1, a_k+1) oriented so their normal is on the side of
  // `upper`). The last quad may be very long, so it is always integrated exactly; others are
  // point doublets beyond six quad sizes.
  Eigen::VectorXd stripInfluence(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                 const Eigen::Vector3d& upper) const {
    struct Quad {
      Eigen::Vector3d v[4], centre, areaVector;
      double size;
    };
    if (a.size() != b.size()) throw std::logic_error("panel method: the two edges of a wake strip differ in length");
    std::vector<Quad> quads;
    for (std::size_t k = 0; k + 1 < a.size(); ++k) {
      Quad q{{a[k], b[k], b[k + 1], a[k + 1]}, {}, {}, 0};
      if ((q.v[2] - q.v[0]).cross(q.v[3] - q.v[1]).dot(upper) < 0) std::swap(q.v[1], q.v[3]);
      q.centre = 0.25 * (q.v[0] + q.v[1] + q.v[2] + q.v[3]);
      q.areaVector = 0.5 * (q.v[2] - q.v[0]).cross(q.v[3] - q.v[1]);
      q.size = std::max((q.v[2] - q.v[0]).norm(), (q.v[3] - q.v[1]).norm());
      quads.push_back(q);
    }
    const int N = int(centroid.size());
    Eigen::VectorXd out(N);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < N; ++i) {
      double dbl = 0;
      for (std::size_t k = 0; k < quads.size(); ++k) {
        const auto& q = quads[k];
        const Eigen::Vector3d R = q.centre - centroid[i];
        const double r = R.norm();
        if (k + 1 < quads.size() && r > 6 * q.size)
          dbl -= q.areaVector.dot(R) / (kFourPi * r * r * r);
        else
          dbl += triangleInfluence(centroid[i], q.v[0], q.v[1], q.v[2]).doublet +
                 triangleInfluence(centroid[i], q.v[0], q.v[2], q.v[3]).doublet;
      }
      out[i] = dbl;
    }
    return out;
  }

  // Radius of the hull of revolution at x; false outside the hull.
  bool hullRadius(double x, double& R) const {
    if (hullX.size() < 2 || x <= hullX.front() || x >= hullX.back()) return false;
    const auto hi = std::upper_bound(hullX.begin(), hullX.end(), x) - hullX.begin();
    R = hullR[hi - 1] + (hullR[hi] - hullR[hi - 1]) * (x - hullX[hi - 1]) / (hullX[hi] - hullX[hi - 1]);
    return true;
  }

  // A point moved radially onto the hull's surface if it lies inside (or always, `attach`);
  // true if it was moved.
  bool keepOutOfHull(Eigen::Vector3d& p, bool attach) const {
    double R;
    if (!hullRadius(p.x(), R)) return false;
    const double rho = std::hypot(p.y(), p.z());
    if ((rho >= R && !attach) || rho < 1e-12 * extent) return false;
    p.y() *= R / rho;
    p.z() *= R / rho;
    return true;
  }

  // Step lengths of the wake paths of a strip whose trailing edge is at x0: fine (L/100) while
  // the hull is still below, then coarse (L/8) up to 1.5 body lengths. Both edges of a strip
  // take the same sequence, so their points pair up into quads.
  std::vector<double> wakeSteps(double x0) const {
    const double fine = extent / 100, coarse = extent / 8;
    std::vector<double> h;
    double travelled = 0;
    while (travelled < 1.5 * extent) {
      h.push_back(!hullX.empty() && x0 - travelled - fine > hullX.front() ? fine : coarse);
      travelled += h.back();
    }
    return h;
  }

  // Path of a trailing-edge vertex along the relative flow −(V + Ω × (x − origin)) (midpoint
  // steps of the given lengths, then one straight segment 50 body lengths long). A path that
  // starts on the hull (a wing root) is kept on it, radially projected, so the sheet stays
  // attached to the hull; others are only kept out of it. `moved` is set when the path
  // differs from the straight line along the onset flow at the vertex.
  std::vector<Eigen::Vector3d> trace(const Eigen::Vector3d& p0, const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                     const Eigen::Vector3d& origin, const std::vector<double>& steps,
                                     bool& moved) const {
    auto direction = [&](const Eigen::Vector3d& x) { return (-(V + Omega.cross(x - origin))).normalized(); };
    double R0;
    const bool onHull = hullRadius(p0.x(), R0) && std::abs(std::hypot(p0.y(), p0.z()) - R0) < 1e-6 * extent;
    std::vector<Eigen::Vector3d> path{p0};
    Eigen::Vector3d p = p0;
    for (double h : steps) {
      p += h * direction(p + 0.5 * h * direction(p));  // midpoint rule
      keepOutOfHull(p, onHull);
      path.push_back(p);
    }
    const Eigen::Vector3d straight = -(V + Omega.cross(p0 - origin)).normalized();
    for (const auto& q : path) moved = moved || ((q - p0) - (q - p0).dot(straight) * straight).norm() > 1e-9 * extent;
    path.push_back(p + 50.0 * extent * direction(p));
    return path;
  }

  // Whether a steady motion moves the wakes off the body axis: WakeModel::OnsetFlow and a
  // motion other than straight ahead without rotation.
  bool alignsWakes(const Eigen::Vector3d& V, const Eigen::Vector3d& Omega) const {
    const double U = V.norm();
    return wakeModel == WakeModel::OnsetFlow && !wakes.empty() && U > 0 &&
           (Omega.norm() * extent > 1e-12 * U || V.x() <= 0 || std::hypot(V.y(), V.z()) > 1e-12 * U);
  }

  // The wake strips carried along the onset flow of a steady motion.
  std::vector<PanelSolver::WakeStrip> onsetWakeStrips(const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                      const Eigen::Vector3d& origin) const {
    const bool rotating = Omega.norm() * extent > 1e-12 * V.norm();
    std::vector<PanelSolver::WakeStrip> strips;
    for (const auto& w : wakes) {
      PanelSolver::WakeStrip s;
      bool moved = false;
      const auto steps = wakeSteps(0.5 * (w.a.x() + w.b.x()));
      s.a = trace(w.a, V, Omega, origin, steps, moved);
      s.b = trace(w.b, V, Omega, origin, steps, moved);
      // Without rotation and without the hull in the way the path is one straight line.
      if (!rotating && !moved) s.a = {s.a.front(), s.a.back()}, s.b = {s.b.front(), s.b.back()};
      strips.push_back(std::move(s));
    }
    return strips;
  }
  std::vector<PanelSolver::WakeStrip> bodyAxisStrips;  // straight aft along −x, built once

  // F = −∮ p n dS and its moment about `origin`, p(i) the pressure p − p∞ on panel i.
  template <class Pressure>
  Eigen::Matrix<double, 6, 1> integratePressure(const Pressure& p, const Eigen::Vector3d& origin,
                                                const std::vector<Eigen::Vector3d>* normals = nullptr) const {
    Eigen::Matrix<double, 6, 1> F = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < int(panels.size()); ++i) {
      const Eigen::Vector3d dF = -p(i) * area[i] * (normals ? (*normals)[i] : normal[i]);
      F.head<3>() += dF;
      F.tail<3>() += (centroid[i] - origin).cross(dF);
    }
    return F;
  }

  // Tangential gradient from the neighbours `nb` of panel i: weighted least squares
  // g = argmin Σ w (Δφ − g·Δx)², w = 1/|Δx|², in a tangent basis (3 × |nb|). Empty when the
  // neighbours do not span the tangent plane (det Σ w ΔxΔxᵀ of the unit directions < minSpan).
  std::optional<Eigen::Matrix<double, 3, Eigen::Dynamic>> leastSquaresGradient(int i, const std::vector<int>& nb,
                                                                               double minSpan = 0) const {
    const Eigen::Vector3d n = normal[i];
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const int m = int(nb.size());
    Eigen::MatrixXd X(m, 2);
    Eigen::VectorXd w(m);
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector3d d = centroid[nb[k]] - centroid[i];
      X(k, 0) = d.dot(t1);
      X(k, 1) = d.dot(t2);
      w[k] = 1.0 / d.squaredNorm();
    }
    const Eigen::Matrix2d XtWX = X.transpose() * w.asDiagonal() * X;
    if (minSpan > 0 && (m < 2 || XtWX.determinant() < minSpan)) return std::nullopt;
    const Eigen::MatrixXd G2 = XtWX.ldlt().solve(X.transpose() * w.asDiagonal());  // 2×m
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = t2;
    return T * G2;
  }

  // Stencils that reach across a wake sheet attached to the surface (a wing root's wake lying
  // on the hull): φ jumps by Δφ there, so a difference across it is not a gradient. A wake's
  // unit doublet influence jumps by 1 across its sheet, so neighbours whose influences from
  // one strip differ by more than 0.3 are on opposite sides (an attached sheet seen from
  // beside its root gives ±¼). Those panels get a one-sided stencil from the remaining
  // neighbours, if they still span the tangent plane. The influences of a wing's strips are
  // summed: the jump is that of the whole sheet.
  using Stencils = std::map<int, std::pair<std::vector<int>, Eigen::Matrix<double, 3, Eigen::Dynamic>>>;
  Stencils cutStencils(const Eigen::MatrixXd& strips) const {
    Stencils out;
    if (strips.cols() == 0) return out;
    int sheets = 0;
    for (const auto& w : wakes) sheets = std::max(sheets, w.sheet + 1);
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(strips.rows(), sheets);
    for (int j = 0; j < int(wakes.size()); ++j) W.col(wakes[j].sheet) += strips.col(j);
    for (int i = 0; i < int(centroid.size()); ++i) {
      std::vector<int> kept;
      for (int j : neighbours[i])
        if (((W.row(j) - W.row(i)).cwiseAbs().maxCoeff()) <= 0.3) kept.push_back(j);
      if (kept.size() == neighbours[i].size()) continue;
      auto G = leastSquaresGradient(i, kept, 1e-3);
      if (G) out.emplace(i, std::make_pair(std::move(kept), std::move(*G)));  // else too few left: full stencil
    }
    return out;
  }
  Stencils baseStencils;

  Eigen::Vector3d surfaceGradient(const Eigen::VectorXd& phi, int i, const Stencils* cut = nullptr) const {
    const Stencils& c = cut ? *cut : baseStencils;
    const auto it = c.find(i);
    const auto& nb = it == c.end() ? neighbours[i] : it->second.first;
    const auto& G = it == c.end() ? gradient[i] : it->second.second;
    Eigen::VectorXd d(nb.size());
    for (std::size_t k = 0; k < nb.size(); ++k) d[k] = phi[nb[k]] - phi[i];
    return G * d;
  }
};

// Body-axis wakes that run into another lifting surface. A sheet shed straight aft lies in
// the plane of its trailing edge and the body axis; a surface downstream in that plane (the
// upper rudder behind the sail once its tip reaches above the sail's root) would sit inside the
// sheet, where the wake's potential jumps by Δφ between collocation points a thickness apart: a
// singular system whose answer flips with round-off (loads out by factors, ±β no longer
// mirrored). In linear lifting-surface theory the downstream surface takes the sheet's
// circulation over (the tandem-wing treatment of vortex-lattice and panel methods: Katz &
// Plotkin, Low-Speed Aerodynamics, 2nd ed., §12.3): the sheet ends on the surface's leading
// edge, the surface's own Kutta condition carries the jump to its trailing edge and its wake
// carries it on. A strip whose two edges meet the surface ends there; a strip that meets it over
// part of its span (the surface's tip inside it) is split, at the tip found by bisection, into an
// absorbed and a free piece carrying the same Δφ.
//
// The free piece's edge is a concentrated vortex running along the absorbing surface's tip. On
// the tip itself it would pass through the tip cap's collocation points (SUBOFF's rudder tips are
// at the hull's largest radius, the sail's root height: Cp = −95 on the upper rudder's cap
// before this treatment). The sheet is a material surface, and the flow round a tip of thickness
// t displaces it by about t/2, so the edge is held that far off the tip along the surface's chord:
// a clearance set by the geometry, not by the mesh (a sheet within it counts as meeting the
// surface). Behind the trailing edge the edge returns to the tip. The clearance is a modelling
// choice and the loads depend on it: on SUBOFF AFF-8 at 4,000 panels and 4° drift, halving or
// doubling it moves Y′ by +0.8 % / −1.0 % and N′ by −1.0 % / +1.3 %, and the vertical force (the
// cap's suction under the edge) by −47 % / +35 %; on a tandem of two coplanar wings the half-span
// rear wing's lift is about 0.56 of its zero-clearance limit (test
// LiftingSurface.TandemWingInTheFrontWakeTakesItsCirculationOver). Only surfaces with a trailing
// edge absorb (the hull and a non-lifting ring have no wake to pass the jump on).
class PanelSolver::Impl::AftRay {
 public:
  AftRay(const SurfaceMesh& mesh, double extent) : mesh_(mesh), extent_(extent) {
    std::set<std::string> lifting;
    for (const auto& te : mesh.trailingEdges) lifting.insert(te.part);
    for (const auto& p : mesh.parts) {
      if (!p.wetted || p.name == "hull" || !lifting.count(p.name)) continue;
      Part part;
      part.name = p.name;
      for (int k = p.firstPanel; k < p.firstPanel + p.panelCount; ++k) {
        const auto& q = mesh.panels[k];
        for (int e = 1; e + 1 < 4; ++e)
          if (q[0] != q[e] && q[e] != q[e + 1] && q[0] != q[e + 1]) part.triangles.push_back({q[0], q[e], q[e + 1]});
        for (int v : q) part.vertices.insert(v);
      }
      part.clearance = 0.5 * (p.sectionThickness > 0 ? p.sectionThickness : tipThickness(part));
      parts_.push_back(std::move(part));
    }
  }

  // The pieces of the body-axis strip of w (shed by part `own`); absorbed leading-edge vertices
  // are marked in cut.
  std::vector<Wake> split(const Wake& w, const std::string& own, std::vector<char>& cut) const {
    Eigen::Vector3d span = w.b - w.a;
    span.x() = 0;
    const double spanLength = span.norm();  // the strip's width across the body axis [m]
    if (spanLength < 1e-12 * extent_) return {w};
    span /= spanLength;
    const auto ha = near(w.a, span, own), hb = near(w.b, span, own);
    if (!ha && !hb) return {w};
    auto at = [&](double s) -> Eigen::Vector3d { return w.a + s * (w.b - w.a); };
    auto absorb = [&](Wake piece, int part) {
      piece.absorbed = true;
      // Each edge ends where a ray just inside the piece meets the surface (a ray on the
      // bisected edge itself may only graze the tip).
      const Eigen::Vector3d in = 1e-3 * (piece.b - piece.a);
      Eigen::Vector3d endA = piece.a, endB = piece.b;
      endA.x() = near(piece.a + in, span, own, part).value_or(*near(piece.a, span, own, part)).x;
      endB.x() = near(piece.b - in, span, own, part).value_or(*near(piece.b, span, own, part)).x;
      piece.pathA = {piece.a, endA};
      piece.pathB = {piece.b, endB};
      markLeadingEdge(piece, parts_[part], cut);
      return piece;
    };
    if (ha && hb && ha->part == hb->part) return {absorb(w, ha->part)};
    // Bisection for the tip plus its clearance: sNear meets the surface (or passes within its
    // clearance), sFree does not.
    const bool fromA = ha.has_value();
    const int part = fromA ? ha->part : hb->part;
    double sNear = fromA ? 0 : 1, sFree = fromA ? 1 : 0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (sNear + sFree);
      (near(at(mid), span, own, part) ? sNear : sFree) = mid;
    }
    const double absorbedShare = fromA ? sNear : 1 - sNear;
    if (absorbedShare < 1e-9) return {w};
    if (absorbedShare > 1 - 1e-9) return {absorb(w, part)};
    Wake inner = w, outer = w;
    const Eigen::Vector3d edge = at(sNear);
    if (fromA)
      inner.b = edge, outer.a = edge;
    else
      inner.a = edge, outer.b = edge;
    // The free piece keeps its clearance along the surface's chord only: behind the surface's
    // trailing edge its edge returns to the tip, onto the edge of the surface's own wake, which
    // carries the absorbed Δφ there, so the two edge vortices cancel downstream instead of
    // trailing as a vortex pair a clearance apart.
    // The tip on the strip's line (extended beyond the strip where the tip is outside it): the
    // clearance back from sNear.
    const double back = parts_[part].clearance / spanLength, sTip = fromA ? sNear - back : sNear + back;
    const Eigen::Vector3d tip = at(sTip), insideTip = at(fromA ? sTip - 1e-3 * back : sTip + 1e-3 * back);
    const auto exit = last(insideTip, part);
    const Eigen::Vector3d downstream(-50.0 * extent_, 0, 0);
    if (exit) {
      const double xTE = *exit, xBack = xTE - 0.01 * extent_;  // back to the tip over L/100
      const Eigen::Vector3d& freeEdge = fromA ? outer.a : outer.b;
      const Eigen::Vector3d& farEdge = fromA ? outer.b : outer.a;
      std::vector<Eigen::Vector3d> nearPath{freeEdge,
                                            {xTE, freeEdge.y(), freeEdge.z()},
                                            {xBack, tip.y(), tip.z()},
                                            Eigen::Vector3d(xBack, tip.y(), tip.z()) + downstream};
      std::vector<Eigen::Vector3d> farPath{farEdge,
                                           {xTE, farEdge.y(), farEdge.z()},
                                           {xBack, farEdge.y(), farEdge.z()},
                                           Eigen::Vector3d(xBack, farEdge.y(), farEdge.z()) + downstream};
      outer.pathA = fromA ? nearPath : farPath;
      outer.pathB = fromA ? farPath : nearPath;
    }
    return {absorb(inner, part), outer};
  }

 private:
  struct Part {
    std::string name;
    std::vector<std::array<int, 3>> triangles;
    std::set<int> vertices;
    double clearance = 0;  // [m]
  };
  struct Hit {
    double x;
    int part;
  };

  // Thickness of a part's tip section: the span direction is the principal axis of its vertices
  // in the y–z plane (across the body axis), the tip the end of it farther from the body axis
  // (the vertices within 2 % of the span of that end), and the thickness their extent across the
  // span (normal to it and to the body axis).
  double tipThickness(const Part& part) const {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int v : part.vertices) mean += mesh_.vertices[v].tail<2>();
    mean /= double(part.vertices.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (int v : part.vertices) {
      const Eigen::Vector2d d = mesh_.vertices[v].tail<2>() - mean;
      scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
    Eigen::Vector2d span = eig.eigenvectors().col(1);
    int hi = *part.vertices.begin(), lo = hi;
    for (int v : part.vertices) {
      const double s = (mesh_.vertices[v].tail<2>() - mean).dot(span);
      if (s > (mesh_.vertices[hi].tail<2>() - mean).dot(span)) hi = v;
      if (s < (mesh_.vertices[lo].tail<2>() - mean).dot(span)) lo = v;
    }
    if (mesh_.vertices[lo].tail<2>().norm() > mesh_.vertices[hi].tail<2>().norm()) span = -span, std::swap(hi, lo);
    const double sTip = (mesh_.vertices[hi].tail<2>() - mean).dot(span);
    const double length = sTip - (mesh_.vertices[lo].tail<2>() - mean).dot(span);
    const Eigen::Vector2d across(-span.y(), span.x());
    double tMin = 0, tMax = 0;
    bool any = false;
    for (int v : part.vertices) {
      const Eigen::Vector2d d = mesh_.vertices[v].tail<2>() - mean;
      if (d.dot(span) < sTip - 0.02 * length) continue;  // not at the tip
      const double t = d.dot(across);
      tMin = any ? std::min(tMin, t) : t, tMax = any ? std::max(tMax, t) : t, any = true;
    }
    return tMax - tMin;
  }

  // Where the line through q along x crosses triangle t: its x, tested in the y–z projection with
  // a round-off tolerance (a ray in a surface's mid-plane meets its leading edge exactly on the
  // panel edges there); nothing for a triangle parallel to x.
  std::optional<double> crossing(const Eigen::Vector3d& q, const std::array<int, 3>& t) const {
    const Eigen::Vector3d &A = mesh_.vertices[t[0]], &B = mesh_.vertices[t[1]], &C = mesh_.vertices[t[2]];
    const double d = (B.y() - A.y()) * (C.z() - A.z()) - (C.y() - A.y()) * (B.z() - A.z());
    if (std::abs(d) < 1e-14 * extent_ * extent_) return std::nullopt;
    const double u = ((q.y() - A.y()) * (C.z() - A.z()) - (C.y() - A.y()) * (q.z() - A.z())) / d;
    const double v = ((B.y() - A.y()) * (q.z() - A.z()) - (q.y() - A.y()) * (B.z() - A.z())) / d;
    if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) return std::nullopt;
    return A.x() + u * (B.x() - A.x()) + v * (C.x() - A.x());
  }

  // The first panel of another lifting part (or of `only`) met by the ray from p + shift straight
  // aft (−x).
  std::optional<Hit> hit(const Eigen::Vector3d& p, const std::string& own, int only = -1,
                         const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) const {
    std::optional<Hit> best;
    for (int k = 0; k < int(parts_.size()); ++k) {
      if (parts_[k].name == own || (only >= 0 && k != only)) continue;
      for (const auto& t : parts_[k].triangles) {
        const auto x = crossing(p + shift, t);
        if (x && *x < p.x() - 1e-9 * extent_ && (!best || *x > best->x)) best = Hit{*x, k};
      }
    }
    return best;
  }

  // The last (most aft) crossing of the ray from p straight aft with a part: the trailing edge
  // of a surface the ray runs through.
  std::optional<double> last(const Eigen::Vector3d& p, int part) const {
    std::optional<double> out;
    for (const auto& t : parts_[part].triangles) {
      const auto x = crossing(p, t);
      if (x && *x < p.x() && (!out || *x < *out)) out = x;
    }
    return out;
  }

  // hit() for the ray from p or from p moved along the strip's span by a part's clearance either
  // way: the sheet through p meets that part or passes within its clearance.
  std::optional<Hit> near(const Eigen::Vector3d& p, const Eigen::Vector3d& span, const std::string& own,
                          int only = -1) const {
    std::optional<Hit> best = hit(p, own, only);
    for (int k = 0; k < int(parts_.size()); ++k) {
      if (parts_[k].name == own || (only >= 0 && k != only) || parts_[k].clearance <= 0) continue;
      for (double side : {1.0, -1.0}) {
        const auto h = hit(p, own, k, side * parts_[k].clearance * span);
        if (h && (!best || h->x > best->x)) best = h;
      }
    }
    return best;
  }

  // Vertices of the absorbing part in the strip's plane and span: its leading edge there, where
  // the surface potential jumps by the absorbed Δφ (and its trailing edge, already a cut).
  void markLeadingEdge(const Wake& piece, const Part& part, std::vector<char>& cut) const {
    Eigen::Vector3d span = piece.b - piece.a;
    span.x() = 0;
    for (int v : part.vertices) {
      const Eigen::Vector3d r = mesh_.vertices[v] - piece.a;
      Eigen::Vector3d ryz = r;
      ryz.x() = 0;
      const double s = ryz.dot(span) / span.squaredNorm();
      if (std::abs(r.dot(piece.normal)) <= 1e-6 * extent_ && s >= -1e-9 && s <= 1 + 1e-9 && r.x() < 0) cut[v] = 1;
    }
  }

  const SurfaceMesh& mesh_;
  double extent_;
  std::vector<Part> parts_;
};

PanelSolver::PanelSolver(const SurfaceMesh& mesh, WakeModel wake) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.mesh = mesh;
  I.wakeModel = wake;
  std::vector<int> solverIndex(mesh.panels.size(), -1);
  for (const auto& p : mesh.parts) {
    if (!p.wetted) continue;  // wing-root caps inside the hull
    for (int k = p.firstPanel; k < p.firstPanel + p.panelCount; ++k) {
      // Hull panels under an appendage root are inside the wing, not wetted: the wing's open
      // root edge, which lies on the hull, closes the hole they leave (a non-conforming
      // junction; checked by the vanishing spanwise force on fins, tests/cfd).
      if (!mesh.covered.empty() && mesh.covered[k]) continue;
      solverIndex[k] = int(I.panels.size());
      I.panels.push_back(k);
    }
  }
  const int N = int(I.panels.size());
  for (int k : I.panels) {
    const Eigen::Vector3d a = mesh.areaVector(k);
    I.centroid.push_back(mesh.centroid(k));
    I.area.push_back(a.norm());
    I.normal.push_back(a.normalized());
  }
  // Influence matrices. Far from a panel its integrals are those of a point source and a
  // point doublet at the centroid (relative error below 1e-4 beyond six panel sizes).
  Eigen::MatrixXd A(N, N);
  I.S.resize(N, N);
  adviseHugePages(A);
  adviseHugePages(I.S);
  std::vector<double> size(N);
  for (int k = 0; k < N; ++k) {
    const auto& q = mesh.panels[I.panels[k]];
    double s = 0;
    for (int e = 0; e < 4; ++e) s = std::max(s, (mesh.vertices[q[e]] - mesh.vertices[q[(e + 2) % 4]]).norm());
    size[k] = s;
  }
  // Columns are independent: one thread per block of source panels.
#pragma omp parallel for schedule(dynamic, 16)
  for (int k = 0; k < N; ++k) {
    const auto& q = mesh.panels[I.panels[k]];
    for (int i = 0; i < N; ++i) {
      const Eigen::Vector3d& P = I.centroid[i];
      const Eigen::Vector3d R = I.centroid[k] - P;
      const double r = R.norm();
      double src, dbl;
      if (i != k && r > 6 * size[k]) {
        src = I.area[k] / (kFourPi * r);
        dbl = -I.area[k] * R.dot(I.normal[k]) / (kFourPi * r * r * r);
      } else {
        src = dbl = 0;
        // Near field: the quadrilateral as four flat triangles about its centroid (a split
        // that is the same for a panel and its mirror image, unlike a diagonal; a non-planar
        // panel next to an appendage root would otherwise break the vehicle's symmetry). For
        // the self panel the collocation point is the common apex, in every triangle's plane,
        // so the doublet takes its principal value 0.
        const Eigen::Vector3d& c = I.centroid[k];
        for (int e = 0; e < 4; ++e) {
          if (q[e] == q[(e + 1) % 4]) continue;
          const auto inf = triangleInfluence(P, c, mesh.vertices[q[e]], mesh.vertices[q[(e + 1) % 4]]);
          src += inf.source;
          if (i != k) dbl += inf.doublet;
        }
      }
      I.S(i, k) = src;
      A(i, k) = (i == k ? 0.5 : 0.0) - dbl;
    }
  }
  // Wakes: constant-strength doublet strips from each trailing-edge segment straight aft.
  // The added masses are those of the impulsive start, before any vorticity is shed, so they
  // come from the matrix without the wakes (solveBodyOnly).
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  I.extent = (hi - lo).norm();
  const Eigen::Vector3d downstream(-50.0 * I.extent, 0, 0);
  const Impl::AftRay aft(mesh, I.extent);
  std::vector<char> cutVertex(mesh.vertices.size(), 0);  // absorbed leading edges (see below)
  for (std::size_t t = 0; t < mesh.trailingEdges.size(); ++t)
    for (std::size_t j = 0; j < mesh.trailingEdges[t].edges.size(); ++j) {
      const auto& te = mesh.trailingEdges[t];
      Impl::Wake w{mesh.vertices[te.edges[j][0]],
                   mesh.vertices[te.edges[j][1]],
                   Eigen::Vector3d::Zero(),
                   solverIndex[te.upperPanels[j]],
                   solverIndex[te.lowerPanels[j]],
                   int(t),
                   false,
                   {},
                   {}};
      if ((w.b - w.a).norm() < 1e-12 || w.upper < 0 || w.lower < 0) continue;  // zero-length TE segment
      w.normal = (w.b - w.a).cross(downstream).normalized();
      if (w.normal.dot(I.centroid[w.upper] - I.centroid[w.lower]) < 0) std::swap(w.a, w.b), w.normal = -w.normal;
      for (auto& piece : aft.split(w, te.part, cutVertex)) I.wakes.push_back(piece);
    }
  I.wakeBase.resize(N, int(I.wakes.size()));
  for (int j = 0; j < int(I.wakes.size()); ++j) {
    const auto& w = I.wakes[j];
    if (!w.pathA.empty())
      I.bodyAxisStrips.push_back({w.pathA, w.pathB});
    else
      I.bodyAxisStrips.push_back({{w.a, w.a + downstream}, {w.b, w.b + downstream}});
    I.wakeBase.col(j) = I.stripInfluence(I.bodyAxisStrips[j].a, I.bodyAxisStrips[j].b, w.normal);
    // φ(P) gains ∫ Δφ ∂/∂n_w (1/4πr) dS over the wake, Δφ = φ_upper − φ_lower.
    A.col(w.upper) -= I.wakeBase.col(j);
    A.col(w.lower) += I.wakeBase.col(j);
  }
  // Hull stations for the wake paths: the largest vertex radius at each x of the hull part.
  for (const auto& p : mesh.parts) {
    if (p.name != "hull") continue;
    std::map<double, double> station;
    for (int k = p.firstPanel; k < p.firstPanel + p.panelCount; ++k)
      for (int v : mesh.panels[k]) {
        const auto& x = mesh.vertices[v];
        double& r = station[x.x()];
        r = std::max(r, std::hypot(x.y(), x.z()));
      }
    for (const auto& [x, r] : station) I.hullX.push_back(x), I.hullR.push_back(r);
  }
  I.lu.compute(std::move(A));

  // Neighbours: panels sharing a vertex.
  std::vector<std::vector<int>> byVertex(mesh.vertices.size());
  for (int i = 0; i < N; ++i)
    for (int v : mesh.panels[I.panels[i]]) byVertex[v].push_back(i);
  I.neighbours.resize(N);
  I.gradient.resize(N);
  // Trailing-edge vertices: panels that meet only there lie on opposite sides of a wake,
  // where φ jumps by Δφ, so they are not neighbours for the surface gradient.
  // The same holds where an absorbed wake ends on a leading edge (cutVertex).
  std::vector<char> onTE = cutVertex;
  for (const auto& te : mesh.trailingEdges)
    for (const auto& e : te.edges) onTE[e[0]] = onTE[e[1]] = 1;
  for (int i = 0; i < N; ++i) {
    std::set<int> nb;
    const auto& pi = mesh.panels[I.panels[i]];
    for (int v : pi)
      for (int j : byVertex[v]) {
        if (j == i) continue;
        bool sharesOrdinaryVertex = false;
        for (int a : pi)
          for (int b : mesh.panels[I.panels[j]])
            if (a == b && !onTE[a]) sharesOrdinaryVertex = true;
        if (sharesOrdinaryVertex) nb.insert(j);
      }
    I.neighbours[i].assign(nb.begin(), nb.end());
    I.gradient[i] = I.leastSquaresGradient(i, I.neighbours[i]).value();
  }
  I.baseStencils = I.cutStencils(I.wakeBase);
}

PanelSolver::~PanelSolver() = default;
PanelSolver::PanelSolver(PanelSolver&&) noexcept = default;

int PanelSolver::panelCount() const { return int(impl_->panels.size()); }
const SurfaceMesh& PanelSolver::mesh() const { return impl_->mesh; }

Eigen::VectorXd PanelSolver::solve(const Eigen::VectorXd& dphidn) const {
  return impl_->lu.solve(Eigen::VectorXd(-(impl_->S * dphidn)));
}

PanelSolver::FlowSolution PanelSolver::uniformFlow(const Eigen::Vector3d& V) const {
  const auto& I = *impl_;
  const int N = panelCount();
  Eigen::VectorXd sigma(N);
  for (int i = 0; i < N; ++i) sigma[i] = -I.normal[i].dot(V);  // no flow through the surface
  FlowSolution f;
  f.phi = solve(sigma);
  f.velocity.resize(N);
  f.cp.resize(N);
  const double V2 = V.squaredNorm();
  for (int i = 0; i < N; ++i) {
    Eigen::Vector3d u = V + I.surfaceGradient(f.phi, i);
    u -= u.dot(I.normal[i]) * I.normal[i];  // the total normal velocity is zero by the boundary condition
    f.velocity[i] = u;
    f.cp[i] = V2 > 0 ? 1.0 - u.squaredNorm() / V2 : 0.0;
  }
  return f;
}

PanelSolver::FlowSolution PanelSolver::steadyMotion(const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                    const Eigen::Vector3d& origin,
                                                    const std::vector<Eigen::Vector3d>* normals,
                                                    const std::vector<double>* circulationScale) const {
  const auto& I = *impl_;
  const int N = panelCount();
  if (normals && int(normals->size()) != N)
    throw std::invalid_argument("steadyMotion: one boundary-condition normal per panel required");
  if (circulationScale && circulationScale->size() != I.mesh.trailingEdges.size())
    throw std::invalid_argument("steadyMotion: one circulation factor per trailing edge required");
  Eigen::VectorXd sigma(N);
  std::vector<Eigen::Vector3d> VB(N);
  for (int i = 0; i < N; ++i) {
    VB[i] = V + Omega.cross(I.centroid[i] - origin);
    // The fluid follows the body's normal motion; a deflected control surface moves its
    // normal (linearised boundary condition, the panel itself stays in place).
    sigma[i] = (normals ? (*normals)[i] : I.normal[i]).dot(VB[i]);
  }
  FlowSolution f;
  const bool aligned = I.alignsWakes(V, Omega);
  // The panels' own normals and body-axis wakes: the solution is the unit motions' combination.
  const bool basis = !normals && !aligned;
  Eigen::Matrix<double, 6, 1> motion;
  motion << V, Omega;
  if (basis) {
    I.ensureBasis(origin);
    f.phi = I.kuttaBasis * motion;
  } else if (normals && !aligned) {
    f.phi = I.deflectedKutta(*normals, sigma, motion, origin);
  } else {
    f.phi = solve(sigma);
  }
  Impl::Stencils stencils;
  const int m = int(I.wakes.size());
  Eigen::MatrixXd W;  // the moved wakes' influences (onset-flow wakes only)
  if (aligned) {
    const auto strips = I.onsetWakeStrips(V, Omega, origin);
    // The moved wakes replace the Kutta columns: A' = A + ΔC K with ΔC = W_body − W_moved
    // (N × m) and K the m × N map φ ↦ Δφ = φ_upper − φ_lower. Woodbury:
    // A'⁻¹b = x₀ − Z (I + K Z)⁻¹ K x₀ with x₀ = A⁻¹b and Z = A⁻¹ΔC (m extra solves).
    W.resize(N, m);
    for (int j = 0; j < m; ++j) W.col(j) = I.stripInfluence(strips[j].a, strips[j].b, I.wakes[j].normal);
    stencils = I.cutStencils(W);
    const Eigen::MatrixXd Z = I.lu.solve(Eigen::MatrixXd(I.wakeBase - W));
    Eigen::MatrixXd capacitance = Eigen::MatrixXd::Identity(m, m);
    Eigen::VectorXd kx(m);
    for (int j = 0; j < m; ++j) {
      capacitance.row(j) += Z.row(I.wakes[j].upper) - Z.row(I.wakes[j].lower);
      kx[j] = f.phi[I.wakes[j].upper] - f.phi[I.wakes[j].lower];
    }
    f.phi -= Z * capacitance.partialPivLu().solve(kx);
  }
  f.wakeStrength.resize(m);
  for (int j = 0; j < m; ++j) f.wakeStrength[j] = f.phi[I.wakes[j].upper] - f.phi[I.wakes[j].lower];
  // Reduced circulation: the wakes keep κ of their Kutta strengths and the body flow follows
  // them, A_body φ = −S σ + W Δφ (A = A_body − W K; the trailing edge is no longer regular).
  if (circulationScale && m > 0 &&
      std::any_of(circulationScale->begin(), circulationScale->end(), [](double k) { return k != 1.0; })) {
    for (int j = 0; j < m; ++j) f.wakeStrength[j] *= (*circulationScale)[I.wakes[j].sheet];
    if (basis) {
      f.phi = I.bodyBasis * motion + I.bodyWakeResponse * f.wakeStrength;
    } else if (!aligned) {
      // A_body⁻¹(−S σ + W Δφ) with A⁻¹(−S σ) = the Kutta potential just found and A⁻¹ W = Z.
      I.ensureBodyZ();
      f.phi = I.bodyOnlyFrom(f.phi + I.bodyZ * f.wakeStrength).col(0);
    } else
      f.phi = I.solveBodyOnly(-(I.S * sigma) + (aligned ? W : I.wakeBase) * f.wakeStrength).col(0);
  }
  f.velocity.resize(N);
  f.cp.resize(N);
  const double q = V.squaredNorm();
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d grad = I.surfaceGradient(f.phi, i, aligned ? &stencils : nullptr) + sigma[i] * I.normal[i];
    f.velocity[i] = grad - VB[i];
    f.cp[i] = q > 0 ? 2 * (VB[i].dot(grad) - 0.5 * grad.squaredNorm()) / q : 0.0;
  }
  return f;
}

Eigen::Matrix<double, 6, 1> PanelSolver::motionLoads(const FlowSolution& flow, const Eigen::Vector3d& V,
                                                     const Eigen::Vector3d& /*Omega*/, double rho,
                                                     const Eigen::Vector3d& origin,
                                                     const std::vector<Eigen::Vector3d>* normals,
                                                     const std::vector<double>* pressureScale) const {
  const double q = 0.5 * rho * V.squaredNorm();
  if (pressureScale)
    return impl_->integratePressure([&](int i) { return q * (*pressureScale)[i] * flow.cp[i]; }, origin, normals);
  return impl_->integratePressure([&](int i) { return q * flow.cp[i]; }, origin, normals);
}

std::vector<PanelSolver::WakeStrip> PanelSolver::wakeGeometry(const Eigen::Vector3d& V, const Eigen::Vector3d& Omega,
                                                              const Eigen::Vector3d& origin) const {
  return impl_->alignsWakes(V, Omega) ? impl_->onsetWakeStrips(V, Omega, origin) : impl_->bodyAxisStrips;
}

std::vector<Eigen::Vector3d> PanelSolver::normals() const { return impl_->normal; }
int PanelSolver::meshPanel(int i) const { return impl_->panels.at(i); }

Eigen::Matrix<double, 6, 1> PanelSolver::pressureLoads(const FlowSolution& flow, const Eigen::Vector3d& V, double rho,
                                                       const Eigen::Vector3d& origin) const {
  // Steady Bernoulli in the onset-flow formulation.
  return impl_->integratePressure([&](int i) { return 0.5 * rho * (V.squaredNorm() - flow.velocity[i].squaredNorm()); },
                                  origin);
}

Eigen::Matrix<double, 6, 6> PanelSolver::addedMass(double rho, const Eigen::Vector3d& origin) const {
  const auto& I = *impl_;
  const int N = panelCount();
  const Eigen::MatrixXd Ngen = I.generalisedNormals(origin);  // generalised normals (n, r × n)
  // Six radiation potentials, without circulation (no Kutta condition: non-circulatory
  // added mass, symmetric by Green's theorem).
  I.ensureBasis(origin);
  const Eigen::MatrixXd& phi = I.bodyBasis;
  Eigen::VectorXd a(N);
  for (int i = 0; i < N; ++i) a[i] = I.area[i];
  Eigen::Matrix<double, 6, 6> M = -rho * Ngen.transpose() * a.asDiagonal() * phi;  // m_ij = −ρ ∮ φ_j n_i dS
  return M;
}

PanelSolver::Trefftz PanelSolver::trefftz(const FlowSolution& flow, double U, double rho) const {
  const auto& I = *impl_;
  Trefftz t;
  // Trace of the wakes in the Trefftz plane (y, z): segments with doublet strength Γ.
  struct Seg {
    Eigen::Vector2d a, b, n;
    double gamma;
  };
  std::vector<Seg> segs, closures;
  for (std::size_t j = 0; j < I.wakes.size(); ++j) {
    const auto& w = I.wakes[j];
    if (w.absorbed) continue;  // its circulation leaves in the absorbing surface's wake
    const double gamma =
        flow.wakeStrength.size() == int(I.wakes.size()) ? flow.wakeStrength[j] : flow.phi[w.upper] - flow.phi[w.lower];
    // The trace far downstream (a free piece beside an absorbing surface has moved back to
    // its tip there).
    const Eigen::Vector3d a = w.pathA.empty() ? w.a : w.pathA.back(), b = w.pathB.empty() ? w.b : w.pathB.back();
    Seg sg{{a.y(), a.z()}, {b.y(), b.z()}, {w.normal.y(), w.normal.z()}, gamma};
    sg.n.normalize();
    segs.push_back(sg);
    // A sheet's root on the hull (its trailing edge's end within a tenth of the local radius of the
    // hull's surface; a tip is a span away): the hull carries the root circulation aft and, closing, sheds it
    // across its axis, so in the Trefftz plane the sheet continues from its root to the axis (the
    // wing–body trace of slender-body theory behind a closed body; without it the root edge is a
    // concentrated vortex and its induced drag is spurious). Closure pieces carry no lift term.
    auto rootOnHull = [&](const Eigen::Vector3d& p) {
      double R;
      if (!I.hullRadius(p.x(), R) || std::abs(std::hypot(p.y(), p.z()) - R) > 0.1 * R) return false;
      for (std::size_t k = 0; k < I.wakes.size(); ++k)
        if (k != j && I.wakes[k].sheet == w.sheet &&
            ((I.wakes[k].a - p).norm() < 1e-9 * I.extent || (I.wakes[k].b - p).norm() < 1e-9 * I.extent))
          return false;  // an inner vertex of the sheet
      return true;
    };
    const Eigen::Vector2d axis = Eigen::Vector2d::Zero();
    if (rootOnHull(w.a)) closures.push_back({axis, sg.a, Eigen::Vector2d::Zero(), gamma});
    if (rootOnHull(w.b)) closures.push_back({sg.b, axis, Eigen::Vector2d::Zero(), gamma});
  }
  const std::size_t lifting = segs.size();
  for (auto c : closures) {
    const Eigen::Vector2d t = c.b - c.a;
    if (t.norm() < 1e-12 * I.extent) continue;
    c.n = Eigen::Vector2d(-t.y(), t.x()).normalized();  // the strips' convention: t turned by +90°
    segs.push_back(c);
  }
  // 2-D potential of the doublet sheets: Γ times the angle the segment subtends / 2π, signed
  // so that it jumps by +Γ from the lower to the upper side.
  auto potential = [&](const Eigen::Vector2d& p) {
    double phi = 0;
    for (const auto& sg : segs) {
      const Eigen::Vector2d ra = sg.a - p, rb = sg.b - p;
      phi += sg.gamma * std::atan2(ra.x() * rb.y() - ra.y() * rb.x(), ra.dot(rb)) / (2 * M_PI);
    }
    return phi;
  };
  // Fix the overall sign from the jump across the first segment.
  double sign = 1;
  if (!segs.empty()) {
    const auto& s0 = segs.front();
    const Eigen::Vector2d mid = 0.5 * (s0.a + s0.b);
    const double eps = 1e-6 * (s0.b - s0.a).norm();
    auto angle = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d ra = s0.a - p, rb = s0.b - p;
      return std::atan2(ra.x() * rb.y() - ra.y() * rb.x(), ra.dot(rb));
    };
    sign = angle(mid + eps * s0.n) - angle(mid - eps * s0.n) > 0 ? 1.0 : -1.0;
  }
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const auto& sg = segs[k];
    const double ds = (sg.b - sg.a).norm();
    const Eigen::Vector2d mid = 0.5 * (sg.a + sg.b);
    const double h = 1e-3 * ds;
    // ∂φ/∂n is continuous across the sheet; a one-sided difference avoids the jump.
    const double dphidn = sign * (potential(mid + 2 * h * sg.n) - potential(mid + h * sg.n)) / h;
    t.inducedDrag += -0.5 * rho * sg.gamma * dphidn * ds;
    if (k >= lifting) continue;
    t.lift += rho * U * sg.gamma * ds;  // Kutta–Joukowski on each strip
    t.gamma.push_back(sg.gamma);
    t.position.push_back(mid.x());
  }
  return t;
}

}  // namespace manta::cfd
