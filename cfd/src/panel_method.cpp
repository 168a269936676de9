#include "manta/cfd/panel_method.hpp"

#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>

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

struct PanelSolver::Impl {
  SurfaceMesh mesh;         // a copy: the solver outlives the caller's mesh
  std::vector<int> panels;  // mesh panel indices used (wetted parts)
  std::vector<Eigen::Vector3d> centroid, normal;
  std::vector<double> area;
  Eigen::MatrixXd S;  // source influence
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  // Influence matrix without the wakes (lifting geometries only) and its factorisation, made
  // on first use by addedMass().
  Eigen::MatrixXd bodyOnly;
  mutable Eigen::PartialPivLU<Eigen::MatrixXd> bodyOnlyLu;
  mutable std::once_flag bodyOnlyFactorised;
  // Least-squares surface-gradient operators: for each panel its neighbours and the 3×k
  // matrix mapping neighbour differences (φ_k − φ_i) to the tangential gradient.
  std::vector<std::vector<int>> neighbours;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> gradient;
  // Wake strips: the TE segment (a, b), its upper normal and the solver indices of the
  // upper and lower TE panels.
  struct Wake {
    Eigen::Vector3d a, b, normal;
    int upper, lower;
  };
  std::vector<Wake> wakes;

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

  Eigen::Vector3d surfaceGradient(const Eigen::VectorXd& phi, int i) const {
    Eigen::VectorXd d(neighbours[i].size());
    for (std::size_t k = 0; k < neighbours[i].size(); ++k) d[k] = phi[neighbours[i][k]] - phi[i];
    return gradient[i] * d;
  }
};

PanelSolver::PanelSolver(const SurfaceMesh& mesh) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.mesh = mesh;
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
  // come from the matrix without the wakes: keep it when there are any.
  if (!mesh.trailingEdges.empty()) I.bodyOnly = A;
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d downstream(-50.0 * (hi - lo).norm(), 0, 0);
  for (const auto& te : mesh.trailingEdges)
    for (std::size_t j = 0; j < te.edges.size(); ++j) {
      Impl::Wake w{mesh.vertices[te.edges[j][0]], mesh.vertices[te.edges[j][1]], Eigen::Vector3d::Zero(),
                   solverIndex[te.upperPanels[j]], solverIndex[te.lowerPanels[j]]};
      if ((w.b - w.a).norm() < 1e-12 || w.upper < 0 || w.lower < 0) continue;  // zero-length TE segment
      w.normal = (w.b - w.a).cross(downstream).normalized();
      if (w.normal.dot(I.centroid[w.upper] - I.centroid[w.lower]) < 0) std::swap(w.a, w.b), w.normal = -w.normal;
      I.wakes.push_back(w);
    }
  for (const auto& w : I.wakes) {
    // Quad (a, b, b + d, a + d), oriented so its normal points to the upper side.
    const Eigen::Vector3d c = w.b + downstream, d = w.a + downstream;
    Eigen::Vector3d v0 = w.a, v1 = w.b, v2 = c, v3 = d;
    if ((v2 - v0).cross(v3 - v1).dot(w.normal) < 0) std::swap(v1, v3);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < N; ++i) {
      const double dbl =
          triangleInfluence(I.centroid[i], v0, v1, v2).doublet + triangleInfluence(I.centroid[i], v0, v2, v3).doublet;
      // φ(P) gains ∫ Δφ ∂/∂n_w (1/4πr) dS over the wake, Δφ = φ_upper − φ_lower.
      A(i, w.upper) -= dbl;
      A(i, w.lower) += dbl;
    }
  }
  I.lu.compute(A);

  // Neighbours: panels sharing a vertex.
  std::vector<std::vector<int>> byVertex(mesh.vertices.size());
  for (int i = 0; i < N; ++i)
    for (int v : mesh.panels[I.panels[i]]) byVertex[v].push_back(i);
  I.neighbours.resize(N);
  I.gradient.resize(N);
  // Trailing-edge vertices: panels that meet only there lie on opposite sides of a wake,
  // where φ jumps by Δφ, so they are not neighbours for the surface gradient.
  std::vector<char> onTE(mesh.vertices.size(), 0);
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
    // Tangent basis and weighted least squares g = argmin Σ w (Δφ − g·Δx)², w = 1/|Δx|².
    const Eigen::Vector3d n = I.normal[i];
    Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const int m = int(I.neighbours[i].size());
    Eigen::MatrixXd X(m, 2);
    Eigen::VectorXd w(m);
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector3d d = I.centroid[I.neighbours[i][k]] - I.centroid[i];
      X(k, 0) = d.dot(t1);
      X(k, 1) = d.dot(t2);
      w[k] = 1.0 / d.squaredNorm();
    }
    const Eigen::Matrix2d XtWX = X.transpose() * w.asDiagonal() * X;
    const Eigen::MatrixXd G2 = XtWX.ldlt().solve(X.transpose() * w.asDiagonal());  // 2×m
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = t2;
    I.gradient[i] = T * G2;
  }
}

PanelSolver::~PanelSolver() = default;
PanelSolver::PanelSolver(PanelSolver&&) noexcept = default;

int PanelSolver::panelCount() const { return int(impl_->panels.size()); }
const SurfaceMesh& PanelSolver::mesh() const { return impl_->mesh; }

Eigen::VectorXd PanelSolver::solve(const Eigen::VectorXd& dphidn) const {
  return impl_->lu.solve(-(impl_->S * dphidn));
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
                                                    const std::vector<Eigen::Vector3d>* normals) const {
  const auto& I = *impl_;
  const int N = panelCount();
  if (normals && int(normals->size()) != N)
    throw std::invalid_argument("steadyMotion: one boundary-condition normal per panel required");
  Eigen::VectorXd sigma(N);
  std::vector<Eigen::Vector3d> VB(N);
  for (int i = 0; i < N; ++i) {
    VB[i] = V + Omega.cross(I.centroid[i] - origin);
    // The fluid follows the body's normal motion; a deflected control surface moves its
    // normal (linearised boundary condition, the panel itself stays in place).
    sigma[i] = (normals ? (*normals)[i] : I.normal[i]).dot(VB[i]);
  }
  FlowSolution f;
  f.phi = solve(sigma);
  f.velocity.resize(N);
  f.cp.resize(N);
  const double q = V.squaredNorm();
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d grad = I.surfaceGradient(f.phi, i) + sigma[i] * I.normal[i];
    f.velocity[i] = grad - VB[i];
    f.cp[i] = q > 0 ? 2 * (VB[i].dot(grad) - 0.5 * grad.squaredNorm()) / q : 0.0;
  }
  return f;
}

Eigen::Matrix<double, 6, 1> PanelSolver::motionLoads(const FlowSolution& flow, const Eigen::Vector3d& V,
                                                     const Eigen::Vector3d& /*Omega*/, double rho,
                                                     const Eigen::Vector3d& origin,
                                                     const std::vector<Eigen::Vector3d>* normals) const {
  const double q = 0.5 * rho * V.squaredNorm();
  return impl_->integratePressure([&](int i) { return q * flow.cp[i]; }, origin, normals);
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
  Eigen::MatrixXd Ngen(N, 6);  // generalised normals (n, r × n)
  for (int i = 0; i < N; ++i) {
    Ngen.block<1, 3>(i, 0) = I.normal[i].transpose();
    Ngen.block<1, 3>(i, 3) = (I.centroid[i] - origin).cross(I.normal[i]).transpose();
  }
  // Six radiation potentials, without circulation (no Kutta condition: non-circulatory
  // added mass, symmetric by Green's theorem).
  const Eigen::MatrixXd rhs = -(I.S * Ngen);
  Eigen::MatrixXd phi;
  if (I.bodyOnly.size() > 0) {
    std::call_once(I.bodyOnlyFactorised, [&] { I.bodyOnlyLu.compute(I.bodyOnly); });
    phi = I.bodyOnlyLu.solve(rhs);
  } else {
    phi = I.lu.solve(rhs);
  }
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
  std::vector<Seg> segs;
  for (const auto& w : I.wakes) {
    Seg sg{{w.a.y(), w.a.z()}, {w.b.y(), w.b.z()}, {w.normal.y(), w.normal.z()}, flow.phi[w.upper] - flow.phi[w.lower]};
    sg.n.normalize();
    segs.push_back(sg);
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
  for (const auto& sg : segs) {
    const double ds = (sg.b - sg.a).norm();
    const Eigen::Vector2d mid = 0.5 * (sg.a + sg.b);
    const double h = 1e-3 * ds;
    // ∂φ/∂n is continuous across the sheet; a one-sided difference avoids the jump.
    const double dphidn = sign * (potential(mid + 2 * h * sg.n) - potential(mid + h * sg.n)) / h;
    t.lift += rho * U * sg.gamma * ds;  // Kutta–Joukowski on each strip
    t.inducedDrag += -0.5 * rho * sg.gamma * dphidn * ds;
    t.gamma.push_back(sg.gamma);
    t.position.push_back(mid.x());
  }
  return t;
}

}  // namespace manta::cfd
