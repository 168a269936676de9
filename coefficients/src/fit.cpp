#include "manta/coefficients/fit.hpp"

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace manta::coefficients {

void FitOptions::validate() const {
  if (!(lossScale > 0) || !std::isfinite(lossScale)) throw std::invalid_argument("fit: lossScale must be positive");
  if (maxIterations < 1) throw std::invalid_argument("fit: maxIterations must be at least 1");
}

double FitResult::operator[](const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return value[Eigen::Index(k)];
  throw std::invalid_argument("fit: no parameter \"" + name + "\"");
}

double FitResult::errorOf(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return standardError[Eigen::Index(k)];
  throw std::invalid_argument("fit: no parameter \"" + name + "\"");
}

namespace {

// Residual of one point of a linear model, r = y − x·θ, with its exact Jacobian −x.
class LinearResidual final : public ceres::CostFunction {
 public:
  LinearResidual(const double* x, int p, double y) : x_(x), p_(p), y_(y) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(p);
  }
  bool Evaluate(double const* const* theta, double* residual, double** jacobian) const override {
    double m = 0;
    for (int k = 0; k < p_; ++k) m += x_[k] * theta[0][k];
    residual[0] = y_ - m;
    if (jacobian && jacobian[0])
      for (int k = 0; k < p_; ++k) jacobian[0][k] = -x_[k];
    return true;
  }

 private:
  const double* x_;
  int p_;
  double y_;
};

// Residual of one point of a general model, for numeric differentiation.
struct ModelResidual {
  const std::function<double(const double*, int)>* f;
  int i;
  double y;
  bool operator()(double const* const* theta, double* residual) const {
    residual[0] = y - (*f)(theta[0], i);
    return std::isfinite(residual[0]);
  }
};

ceres::LossFunction* makeLoss(const FitOptions& o) {
  switch (o.loss) {
    case FitOptions::Loss::Huber:
      return new ceres::HuberLoss(o.lossScale);
    case FitOptions::Loss::Cauchy:
      return new ceres::CauchyLoss(o.lossScale);
    default:
      return nullptr;
  }
}

void checkData(const std::vector<std::string>& names, const std::vector<double>& y) {
  if (names.empty()) throw std::invalid_argument("fit: no parameters");
  if (y.size() <= names.size())
    throw std::invalid_argument("fit: " + std::to_string(y.size()) + " points are too few for " +
                                std::to_string(names.size()) + " parameters (need more points than parameters)");
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i])) throw std::invalid_argument("fit: data point " + std::to_string(i) + " is not finite");
}

// Solves `problem` for the block `theta` and fills the result's statistics.
FitResult finish(ceres::Problem& problem, std::vector<double>& theta, const std::vector<std::string>& names,
                 const std::vector<double>& y, const std::function<double(int)>& model, const FitOptions& o) {
  ceres::Solver::Options so;
  so.linear_solver_type = o.linearSolver == FitOptions::LinearSolver::SparseNormalCholesky
                              ? ceres::SPARSE_NORMAL_CHOLESKY
                              : ceres::DENSE_QR;
  so.max_num_iterations = o.maxIterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  FitResult r;
  r.names = names;
  r.summary = summary.BriefReport();
  r.converged = summary.IsSolutionUsable();
  const int n = int(y.size()), p = int(names.size());
  r.points = n;
  r.value = Eigen::Map<const Eigen::VectorXd>(theta.data(), p);
  r.residuals.resize(n);
  double ybar = 0;
  for (double v : y) ybar += v / n;
  double ssr = 0, sst = 0;
  for (int i = 0; i < n; ++i) {
    r.residuals[i] = y[i] - model(i);
    ssr += r.residuals[i] * r.residuals[i];
    sst += (y[i] - ybar) * (y[i] - ybar);
  }
  r.rSquared = sst > 0 ? 1 - ssr / sst : 1.0;
  r.rms = std::sqrt(ssr / n);
  // Covariance of the estimate: Ceres gives (JᵀJ)⁻¹ (the loss-weighted Jacobian); scale by
  // the residual variance so the errors are those of least squares with unknown noise.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // a rank-deficient design is reported, not inverted
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
  if (!cov.Compute(blocks, &problem)) throw std::invalid_argument("fit: the design is rank-deficient");
  Eigen::MatrixXd C(p, p);
  cov.GetCovarianceBlock(theta.data(), theta.data(), C.data());
  const Eigen::MatrixXd Ct = C.transpose();  // Ceres writes row-major
  const double s2 = ssr / double(n - p);
  r.covariance = s2 * Ct;
  r.standardError = r.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int k = 0; k < p; ++k)
    if (!std::isfinite(r.standardError[k]) || C(k, k) > 1e12 * (1 + std::abs(r.value[k])))
      throw std::invalid_argument("fit: parameter \"" + names[k] + "\" is not determined by the data");
  return r;
}

}  // namespace

FitResult fitLinear(const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns,
                    const std::vector<double>& y, const FitOptions& options) {
  options.validate();
  checkData(names, y);
  const int n = int(y.size()), p = int(names.size());
  if (int(columns.size()) != p) throw std::invalid_argument("fit: one regressor column per parameter required");
  for (int k = 0; k < p; ++k) {
    if (int(columns[k].size()) != n)
      throw std::invalid_argument("fit: regressor \"" + names[k] + "\" has " + std::to_string(columns[k].size()) +
                                  " values for " + std::to_string(n) + " points");
    for (double v : columns[k])
      if (!std::isfinite(v)) throw std::invalid_argument("fit: regressor \"" + names[k] + "\" is not finite");
  }
  // Row-major design for the cost functions; the exact solution of the normal equations is
  // the starting point, so Ceres only confirms it (and applies a robust loss if asked).
  std::vector<double> X(std::size_t(n) * p);
  Eigen::MatrixXd A(n, p);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < p; ++k) X[std::size_t(i) * p + k] = A(i, k) = columns[k][i];
  const Eigen::VectorXd yv = Eigen::Map<const Eigen::VectorXd>(y.data(), n);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < p) throw std::invalid_argument("fit: the design is rank-deficient (regressors not independent)");
  const Eigen::VectorXd start = qr.solve(yv);
  std::vector<double> theta(start.data(), start.data() + p);
  ceres::Problem problem;
  for (int i = 0; i < n; ++i)
    problem.AddResidualBlock(new LinearResidual(&X[std::size_t(i) * p], p, y[i]), makeLoss(options), theta.data());
  auto model = [&](int i) {
    double m = 0;
    for (int k = 0; k < p; ++k) m += X[std::size_t(i) * p + k] * theta[k];
    return m;
  };
  FitResult r = finish(problem, theta, names, y, model, options);
  r.xMin = *std::min_element(columns[0].begin(), columns[0].end());
  r.xMax = *std::max_element(columns[0].begin(), columns[0].end());
  return r;
}

FitResult fitModel(const std::vector<std::string>& names, const std::function<double(const double*, int)>& f,
                   const std::vector<double>& y, const std::vector<double>& initial, const FitOptions& options,
                   const std::vector<double>& x) {
  options.validate();
  checkData(names, y);
  const int n = int(y.size()), p = int(names.size());
  if (int(initial.size()) != p) throw std::invalid_argument("fit: one initial value per parameter required");
  std::vector<double> theta = initial;
  ceres::Problem problem;
  for (int i = 0; i < n; ++i) {
    auto* cost =
        new ceres::DynamicNumericDiffCostFunction<ModelResidual, ceres::CENTRAL>(new ModelResidual{&f, i, y[i]});
    cost->AddParameterBlock(p);
    cost->SetNumResiduals(1);
    problem.AddResidualBlock(cost, makeLoss(options), theta.data());
  }
  FitResult r = finish(
      problem, theta, names, y, [&](int i) { return f(theta.data(), i); }, options);
  if (!x.empty()) {
    r.xMin = *std::min_element(x.begin(), x.end());
    r.xMax = *std::max_element(x.begin(), x.end());
  }
  return r;
}

}  // namespace manta::coefficients
