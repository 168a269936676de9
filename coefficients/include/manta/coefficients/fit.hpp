// Least-squares fits of hydrodynamic coefficients with Ceres, with standard errors from the
// covariance of the estimate (Ceres Solver, http://ceres-solver.org: Problem, Solve, Covariance).
//
// A fit takes a model, data points and the names of its parameters (coefficients in the prime
// system, e.g. "Yv", "Yv|v|"), and returns the estimate, its covariance scaled by the residual
// variance s² = Σr²/(n − p) (so standard errors are those of ordinary least squares), R², the
// residuals and the range of the data used. Options → validation → Summary, as Ceres does.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace manta::coefficients {

struct FitOptions {
  enum class Loss { Squared, Huber, Cauchy };
  Loss loss = Loss::Squared;  ///< robust loss for noisy data (OpenFOAM runs, tank data)
  double lossScale = 1.0;     ///< residual size where a robust loss starts to down-weight [units of y]
  /// Linear solver: dense QR for small problems, sparse normal Cholesky (SuiteSparse CHOLMOD
  /// through Ceres) for joint fits with many coefficients and points.
  enum class LinearSolver { DenseQr, SparseNormalCholesky };
  LinearSolver linearSolver = LinearSolver::DenseQr;
  int maxIterations = 100;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct FitResult {
  std::vector<std::string> names;  ///< parameter names, in order
  Eigen::VectorXd value;           ///< estimates
  Eigen::VectorXd standardError;   ///< sqrt(diag(covariance))
  Eigen::MatrixXd covariance;      ///< s² (JᵀJ)⁻¹ at the solution
  Eigen::VectorXd residuals;       ///< y − model, per point
  double rSquared = 0;             ///< 1 − Σr² / Σ(y − ȳ)²
  double rms = 0;                  ///< sqrt(Σr²/n)
  int points = 0;
  double xMin = 0, xMax = 0;  ///< range of the first regressor (for reports)
  bool converged = false;
  std::string summary;  ///< Ceres' brief report

  double operator[](const std::string& name) const;  ///< value by name; throws if unknown
  double errorOf(const std::string& name) const;     ///< standard error by name
};

/// Linear-in-parameters model y = Σ_k θ_k x_k: one regressor column per parameter (for
/// example v′ and v′|v′| for Y′ = Y′v v′ + Y′v|v| v′|v′|). Throws std::invalid_argument for
/// mismatched sizes, non-finite data, too few points (n ≤ p) or a rank-deficient design.
FitResult fitLinear(const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns,
                    const std::vector<double>& y, const FitOptions& options = {});

/// General model y_i = f(θ, i) (for example a cross-flow C_D fitted through a strip integral),
/// differentiated numerically (central differences); starts from `initial`.
FitResult fitModel(const std::vector<std::string>& names, const std::function<double(const double* theta, int i)>& f,
                   const std::vector<double>& y, const std::vector<double>& initial, const FitOptions& options = {},
                   const std::vector<double>& x = {});

}  // namespace manta::coefficients
