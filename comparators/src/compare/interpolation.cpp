#include "compare/interpolation.hpp"

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dmhs::compare {

Method method_from_name(const std::string& name) {
  if (name == "shepard") return Method::shepard;
  if (name == "mls") return Method::mls;
  throw std::runtime_error("interpolation method '" + name + "': allowed shepard, mls");
}

const char* method_name(Method m) { return m == Method::shepard ? "shepard" : "mls"; }

double wendland_c2_2d(double r, double rc) {
  const double q = r / rc;
  if (q >= 1) return 0;
  const double a = 1 - q;
  return 7.0 / (std::numbers::pi * rc * rc) * a * a * a * a * (1 + 4 * q);
}

namespace {

// The source points, with periodic images of those within one support of either end
// (image k refers back to sample source[k]).
struct SourcePoints {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkStaticPointLocator> locator;
  std::vector<std::size_t> source;
  std::vector<double> x, y;
};

void build_sources(const Samples& s, const InterpolationOptions& opt, SourcePoints& sp) {
  vtkNew<vtkPoints> pts;
  auto add = [&](std::size_t k, double x) {
    sp.source.push_back(k);
    sp.x.push_back(x);
    sp.y.push_back(s.y[k]);
    pts->InsertNextPoint(x, s.y[k], 0.0);
  };
  for (std::size_t k = 0; k < s.size(); ++k) {
    add(k, s.x[k]);
    if (opt.period_x > 0) {
      if (s.x[k] < opt.support) add(k, s.x[k] + opt.period_x);
      if (s.x[k] > opt.period_x - opt.support) add(k, s.x[k] - opt.period_x);
    }
  }
  sp.poly->SetPoints(pts);
  sp.locator->SetDataSet(sp.poly);
  sp.locator->BuildLocator();
}

}  // namespace

Interpolated interpolate(const Samples& from, const std::vector<double>& tx, const std::vector<double>& ty,
                         const std::vector<std::string>& names, const InterpolationOptions& opt) {
  if (!(opt.support > 0)) throw std::runtime_error("interpolation support must be positive");
  if (from.size() == 0) throw std::runtime_error("interpolation: no source samples");
  if (!opt.fluid_nx.empty() && (opt.fluid_nx.size() != tx.size() || opt.fluid_ny.size() != tx.size()))
    throw std::runtime_error("interpolation: one normal per target point needed");
  std::vector<const Field*> src;
  Interpolated out;
  for (const auto& n : names) {
    src.push_back(&from.field(n));
    Field f;
    f.components = src.back()->components;
    f.values.assign(tx.size() * static_cast<std::size_t>(f.components), std::numeric_limits<double>::quiet_NaN());
    out.fields[n] = std::move(f);
  }
  std::vector<Field*> dst;
  for (const auto& n : names) dst.push_back(&out.fields[n]);
  out.covered.assign(tx.size(), 0);
  out.kernel_sum.assign(tx.size(), 0.0);

  SourcePoints sp;
  build_sources(from, opt, sp);
  vtkNew<vtkIdList> ids;
  const double rc = opt.support;
  for (std::size_t i = 0; i < tx.size(); ++i) {
    const double at[3] = {tx[i], ty[i], 0.0};
    sp.locator->FindPointsWithinRadius(rc, at, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    // Kernel sum S and, for MLS, the scaled moment matrix M = sum w p p^T.
    double S = 0;
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    const bool one_sided = !opt.fluid_nx.empty();
    for (vtkIdType a = 0; a < n; ++a) {
      const auto j = static_cast<std::size_t>(ids->GetId(a));
      const double rx = sp.x[j] - tx[i], ry = sp.y[j] - ty[i];
      if (one_sided && rx * opt.fluid_nx[i] + ry * opt.fluid_ny[i] <= 0) continue;
      const double w = from.weight[sp.source[j]] * wendland_c2_2d(std::hypot(rx, ry), rc);
      S += w;
      const Eigen::Vector3d p(1.0, rx / rc, ry / rc);
      M += w * p * p.transpose();
    }
    out.kernel_sum[i] = S;
    if (S < opt.min_kernel_sum) continue;
    // Weights c_j with f(x) = sum_j c_j f_j: Shepard c_j = w_j / S; MLS c_j = w_j e_0^T M^-1 p_j.
    Eigen::Vector3d row(1.0 / S, 0, 0);
    if (opt.method == Method::mls) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
      const auto ev = es.eigenvalues();
      if (!(ev.minCoeff() > 0) || ev.maxCoeff() > opt.max_condition * ev.minCoeff()) continue;
      row = M.ldlt().solve(Eigen::Vector3d(1, 0, 0));  // M symmetric: e_0^T M^-1 = (M^-1 e_0)^T
    }
    for (std::size_t f = 0; f < dst.size(); ++f)
      for (int c = 0; c < dst[f]->components; ++c) dst[f]->values[i * dst[f]->components + c] = 0;
    for (vtkIdType a = 0; a < n; ++a) {
      const auto j = static_cast<std::size_t>(ids->GetId(a));
      const std::size_t k = sp.source[j];
      const double rx = sp.x[j] - tx[i], ry = sp.y[j] - ty[i];
      if (one_sided && rx * opt.fluid_nx[i] + ry * opt.fluid_ny[i] <= 0) continue;
      const double w = from.weight[k] * wendland_c2_2d(std::hypot(rx, ry), rc);
      const double cj = w * (row[0] + row[1] * rx / rc + row[2] * ry / rc);
      for (std::size_t f = 0; f < dst.size(); ++f)
        for (int c = 0; c < dst[f]->components; ++c)
          dst[f]->values[i * dst[f]->components + c] += cj * src[f]->at(k, c);
    }
    out.covered[i] = 1;
    ++out.covered_count;
  }
  return out;
}

}  // namespace dmhs::compare
