// The leaflet as a continuum: a clamped plane-strain elastic strip under uniform
// pressure, solved with deal.II (Q2 elements, in the manner of step-8), refined
// until the tip deflection converges.
//
//   strip   [0, L] x [-d/2, d/2], Young's modulus E, Poisson's ratio nu;
//   clamp   u = 0 on x = 0 (the leaflet's root in the wall);
//   load    traction (0, -q) on the upper face y = d/2, other faces free.
//
// Linear elasticity, plane strain: find u with
//     int_Omega  lambda (div u)(div v) + 2 mu eps(u) : eps(v)  dx  =  int_top t . v ds
// for every v vanishing on the clamp, lambda = E nu / ((1 + nu)(1 - 2 nu)),
// mu = E / (2 (1 + nu)). The tip deflection is -u_y at (L, 0). Each refinement
// halves the cells; the convergence table gives the deflection, its change and the
// observed order, and the Richardson extrapolation of the last three levels.
//
// Usage: leaflet_strip --length L --thickness d --modulus E --poisson nu --pressure q
//                      [--levels R] [--json FILE]
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace dealii;

namespace {

struct Parameters {
  double length = 0.016, thickness = 1e-3, modulus = 1e6, poisson = 0.3, pressure = 1.0;
  int levels = 5;
  std::string json;
};

struct LevelResult {
  unsigned int cells, dofs;
  double tip_deflection;
};

// One solve on the strip meshed with cells of aspect one (L/d by 1), refined r times.
LevelResult solve(const Parameters& p, unsigned int r) {
  Triangulation<2> tria;
  const unsigned int nx = static_cast<unsigned int>(std::lround(p.length / p.thickness));
  GridGenerator::subdivided_hyper_rectangle(tria, {nx, 1u}, Point<2>(0, -0.5 * p.thickness),
                                            Point<2>(p.length, 0.5 * p.thickness), true);
  // colorize: boundary id 0 at x = 0, 1 at x = L, 2 at y = -d/2, 3 at y = +d/2
  tria.refine_global(r);
  FESystem<2> fe(FE_Q<2>(2), 2);
  DoFHandler<2> dof(tria);
  dof.distribute_dofs(fe);
  AffineConstraints<double> constraints;
  VectorTools::interpolate_boundary_values(dof, 0, Functions::ZeroFunction<2>(2), constraints);
  constraints.close();
  DynamicSparsityPattern dsp(dof.n_dofs());
  DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
  SparsityPattern sp;
  sp.copy_from(dsp);
  SparseMatrix<double> A(sp);
  Vector<double> b(dof.n_dofs()), u(dof.n_dofs());

  const double E = p.modulus, nu = p.poisson;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const QGauss<2> quad(3);
  const QGauss<1> face_quad(3);
  FEValues<2> fv(fe, quad, update_gradients | update_JxW_values);
  FEFaceValues<2> ffv(fe, face_quad, update_values | update_JxW_values);
  const unsigned int n = fe.n_dofs_per_cell();
  FullMatrix<double> Ac(n, n);
  Vector<double> bc(n);
  std::vector<types::global_dof_index> ids(n);
  for (const auto& cell : dof.active_cell_iterators()) {
    fv.reinit(cell);
    Ac = 0;
    bc = 0;
    for (unsigned int i = 0; i < n; ++i) {
      const unsigned int ci = fe.system_to_component_index(i).first;
      for (unsigned int j = 0; j < n; ++j) {
        const unsigned int cj = fe.system_to_component_index(j).first;
        for (unsigned int q = 0; q < quad.size(); ++q)
          // lambda d_ci phi_i d_cj phi_j + mu d_cj phi_i d_ci phi_j + mu delta_ij grad phi_i . grad phi_j
          Ac(i, j) += (fv.shape_grad(i, q)[ci] * fv.shape_grad(j, q)[cj] * lambda +
                       fv.shape_grad(i, q)[cj] * fv.shape_grad(j, q)[ci] * mu +
                       (ci == cj ? fv.shape_grad(i, q) * fv.shape_grad(j, q) * mu : 0.0)) *
                      fv.JxW(q);
      }
    }
    for (unsigned int f = 0; f < GeometryInfo<2>::faces_per_cell; ++f) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != 3) continue;
      ffv.reinit(cell, f);
      for (unsigned int i = 0; i < n; ++i)
        if (fe.system_to_component_index(i).first == 1)
          for (unsigned int q = 0; q < face_quad.size(); ++q) bc(i) += -p.pressure * ffv.shape_value(i, q) * ffv.JxW(q);
    }
    cell->get_dof_indices(ids);
    constraints.distribute_local_to_global(Ac, bc, ids, A, b);
  }
  SparseDirectUMFPACK solver;
  solver.initialize(A);
  solver.vmult(u, b);
  constraints.distribute(u);
  Vector<double> tip(2);
  VectorTools::point_value(dof, u, Point<2>(p.length, 0.0), tip);
  return {tria.n_active_cells(), static_cast<unsigned int>(dof.n_dofs()), -tip(1)};
}

}  // namespace

int main(int argc, char** argv) {
  Parameters p;
  std::map<std::string, double*> num{{"--length", &p.length},   {"--thickness", &p.thickness},
                                     {"--modulus", &p.modulus}, {"--poisson", &p.poisson},
                                     {"--pressure", &p.pressure}};
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = argv[k], value = argv[k + 1];
    if (num.count(key)) *num[key] = std::stod(value);
    else if (key == "--levels") p.levels = std::stoi(value);
    else if (key == "--json") p.json = value;
    else {
      std::cerr << "leaflet_strip: unknown option " << key << "\n";
      return 2;
    }
  }
  if (!(p.length > 0 && p.thickness > 0 && p.modulus > 0 && p.poisson > -1 && p.poisson < 0.5 && p.levels >= 3)) {
    std::cerr << "leaflet_strip: need length, thickness, modulus > 0, poisson in (-1, 0.5), levels >= 3\n";
    return 2;
  }
  std::vector<LevelResult> res;
  std::printf("%6s %8s %10s %16s %12s %8s\n", "level", "cells", "dofs", "tip defl. [m]", "change", "order");
  for (int r = 0; r < p.levels; ++r) {
    res.push_back(solve(p, static_cast<unsigned int>(r)));
    const auto& c = res.back();
    double change = NAN, order = NAN;
    if (r >= 1) change = c.tip_deflection - res[r - 1].tip_deflection;
    if (r >= 2) order = std::log2((res[r - 1].tip_deflection - res[r - 2].tip_deflection) / change);
    std::printf("%6d %8u %10u %16.10e %12.3e %8.3f\n", r, c.cells, c.dofs, c.tip_deflection, change, order);
  }
  // Richardson extrapolation from the last three levels with their observed order.
  const double f1 = res[res.size() - 1].tip_deflection, f2 = res[res.size() - 2].tip_deflection,
               f3 = res[res.size() - 3].tip_deflection;
  const double order = std::log2((f3 - f2) / (f2 - f1));
  const double extrapolated = f1 + (f1 - f2) / (std::pow(2.0, order) - 1.0);
  const double Ep = p.modulus / (1 - p.poisson * p.poisson);
  const double eb = p.pressure * std::pow(p.length, 4) / (8.0 * Ep * std::pow(p.thickness, 3) / 12.0);
  std::printf("extrapolated %.10e m (order %.3f); Euler-Bernoulli (plane strain) q L^4 / (8 E' d^3 / 12) = %.10e m\n",
              extrapolated, order, eb);
  if (!p.json.empty()) {
    std::ofstream out(p.json);
    out.precision(17);
    out << "{\n  \"length_m\": " << p.length << ",\n  \"thickness_m\": " << p.thickness << ",\n  \"modulus_pa\": "
        << p.modulus << ",\n  \"poisson_ratio\": " << p.poisson << ",\n  \"pressure_pa\": " << p.pressure
        << ",\n  \"elements\": \"Q2\",\n  \"levels\": [\n";
    for (std::size_t k = 0; k < res.size(); ++k)
      out << "    {\"cells\": " << res[k].cells << ", \"dofs\": " << res[k].dofs
          << ", \"tip_deflection_m\": " << res[k].tip_deflection << "}" << (k + 1 < res.size() ? "," : "") << "\n";
    out << "  ],\n  \"observed_order\": " << order << ",\n  \"tip_deflection_extrapolated_m\": " << extrapolated
        << ",\n  \"tip_deflection_finest_m\": " << f1 << ",\n  \"euler_bernoulli_plane_strain_m\": " << eb << "\n}\n";
  }
  return 0;
}
