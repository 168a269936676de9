#include "manta/coefficients/distribution.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <map>
#include <stdexcept>

#include "manta/coefficients/terms.hpp"

namespace manta::coefficients {

CoefficientSpread CoefficientSpread::parse(const std::string& text, const std::string& where) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("(command line)", where, "expected KEY=SIGMA or KEY=P% (e.g. Nr=10%), got \"" + text + "\"");
  CoefficientSpread s;
  s.key = text.substr(0, eq);
  std::string v = text.substr(eq + 1);
  if (v.back() == '%') s.relative = true, v.pop_back();
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x) || x < 0)
    throw InputError("(command line)", where, "\"" + text + "\": the spread must be a non-negative number");
  s.sigma = s.relative ? x / 100 : x;
  if (s.key != "*" && termIndex(s.key) < 0)
    throw InputError("(command line)", where, "\"" + s.key + "\" is not a coefficient name");
  return s;
}

void DistributionOptions::validate() const {
  if (!(coverageFactor > 0)) throw std::invalid_argument("coverage_factor: must be positive");
  for (const auto& s : spreads)
    if (!(s.sigma >= 0) || !std::isfinite(s.sigma)) throw std::invalid_argument("spread " + s.key + ": must be >= 0");
}

int CoefficientDistribution::index(const std::string& key) const {
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return static_cast<int>(i);
  return -1;
}

CoefficientDistribution coefficientDistribution(const CoefficientSet& set, const DistributionOptions& o) {
  o.validate();
  const std::string file = set.sourceFile.empty() ? "(coefficient set)" : set.sourceFile;
  // Variances and covariances by key pair; the keys in the set's order.
  std::map<std::pair<std::string, std::string>, double> cov;
  std::map<std::string, std::vector<std::string>> parts;
  auto addVariance = [&](const std::string& k, double var, const std::string& what) {
    if (!(var > 0)) return;
    cov[{k, k}] += var;
    parts[k].push_back(what);
  };
  for (const auto& [key, c] : set.coefficients) {
    if (o.fitCovariance && !c.covariance.empty()) {
      for (const auto& [other, v] : c.covariance) {
        if (other == key) {
          addVariance(key, v, fmt::format("fit σ {:.2g}", std::sqrt(v)));
        } else if (set.has(other) && set.coefficients.at(other).covariance.count(key)) {
          cov[{key, other}] += v;  // the pair is stored on both sides; each side adds its own entry
        }
      }
    } else if (o.fitCovariance && c.stderr_) {
      addVariance(key, *c.stderr_ * *c.stderr_, fmt::format("fit σ {:.2g}", *c.stderr_));
    }
    if (o.discretisation && c.uNum) {
      const double u = *c.uNum / o.coverageFactor;
      addVariance(key, u * u, fmt::format("U_num/{:g} {:.2g}", o.coverageFactor, u));
    }
  }
  for (const auto& s : o.spreads) {
    if (s.key != "*" && !set.has(s.key))
      throw InputError(file, "spread", "the set has no coefficient " + s.key + " to spread");
    for (const auto& [key, c] : set.coefficients) {
      if (s.key != key && !(s.key == "*" && set.has(key))) continue;
      const double sigma = s.relative ? s.sigma * std::abs(c.value) : s.sigma;
      addVariance(key, sigma * sigma,
                  s.relative ? fmt::format("user {:g} %", 100 * s.sigma) : fmt::format("user σ {:.2g}", sigma));
    }
  }
  CoefficientDistribution d;
  for (const auto& [key, c] : set.coefficients)
    if (cov.count({key, key}))
      d.keys.push_back(key), d.components.push_back(fmt::format("{}", fmt::join(parts[key], "; ")));
  const auto n = static_cast<Eigen::Index>(d.keys.size());
  d.mean.resize(n);
  d.covariance = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    d.mean[i] = set.get(d.keys[std::size_t(i)]);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto it = cov.find({d.keys[std::size_t(i)], d.keys[std::size_t(j)]});
      if (it != cov.end()) d.covariance(i, j) = it->second;
    }
  }
  return d;
}

CoefficientSampler::CoefficientSampler(const CoefficientDistribution& d, std::uint64_t seed)
    : mean_(d.mean), engine_(seed) {
  // Symmetric square root: covariance = R R (R = V sqrt(Λ) Vᵀ), round-off negatives clipped.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.covariance);
  const Eigen::VectorXd lambda = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  root_ = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
}

Eigen::VectorXd CoefficientSampler::next() {
  Eigen::VectorXd z(mean_.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = normal_(engine_);
  return mean_ + root_ * z;
}

CoefficientSet withValues(const CoefficientSet& set, const std::vector<std::string>& keys,
                          const Eigen::VectorXd& values) {
  CoefficientSet s = set;
  for (std::size_t i = 0; i < keys.size(); ++i) s.coefficients[keys[i]].value = values[Eigen::Index(i)];
  return s;
}

}  // namespace manta::coefficients
