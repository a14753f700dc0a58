#pragma once
// Options of the pose-graph optimizer (defaults chosen for the standard benchmarks; see the README).
#include <optional>
#include <string>

#include "mapstation/posegraph/graph.hpp"
#include "mapstation/posegraph/parameterization.hpp"

namespace mapstation::posegraph {

// Sparse Cholesky of the damped normal equations. All reuse the symbolic factorization (fill
// reducing ordering) across iterations: the sparsity pattern of a pose graph never changes.
// Measured (posegraph_bench): CHOLMOD's supernodal factorization wins when the factor is dense
// (sphere2500), Eigen's simplicial LDL' when it is not (2D graphs, parking-garage), where it
// also beats CHOLMOD's simplicial mode. Auto runs CHOLMOD's analysis and keeps CHOLMOD when the
// factor is dense (flops per factor nonzero >= 150, see block_normal_equations.hpp), else
// switches to Eigen; Summary::linear_solver_used says which ran.
enum class LinearSolverType { Auto, Cholmod, EigenLDLT };
const char* linearSolverName(LinearSolverType type);  // "auto", "cholmod", "eigen-ldlt"
std::optional<LinearSolverType> linearSolverFromName(const std::string& name);

// The fill-reducing ordering of the sparse Cholesky (CHOLMOD; the Eigen solver always uses its
// own AMD on the scalar matrix). Orderings on the block graph are n x n instead of nD x nD.
//  - BlockAmd: approximate minimum degree on the block graph (what Ceres does).
//  - BlockNestedDissection: METIS nested dissection on the block graph (less fill on mesh-like
//    3D graphs, a slower analysis once).
//  - CholmodDefault: CHOLMOD's own choice on the scalar matrix (AMD, METIS if the fill is high).
enum class FillOrdering { BlockAmd, BlockNestedDissection, CholmodDefault };
const char* fillOrderingName(FillOrdering ordering);  // "block-amd", "block-nesdis", "cholmod"
std::optional<FillOrdering> fillOrderingFromName(const std::string& name);

// Where the optimizer starts: the Values passed in (File), the odometry chain / spanning tree of
// the edges, or the chordal relaxation (Carlone et al., ICRA 2015). See initialization.hpp.
enum class Initialization { File, Odometry, Chordal };
const char* initializationName(Initialization init);  // "file", "odometry", "chordal"
std::optional<Initialization> initializationFromName(const std::string& name);

struct OptimizerOptions {
  Parameterization parameterization = Parameterization::Quaternion;
  LinearSolverType linear_solver = LinearSolverType::Auto;
  FillOrdering ordering = FillOrdering::BlockAmd;
  // Applied to every edge without its own kernel. The scale is in whitened units (sqrt of chi2).
  RobustKernel robust;
  int max_iterations = 100;
  // Stop when the relative cost decrease of an accepted step is below this (Ceres: 1e-6).
  double function_tolerance = 1e-8;
  // Stop when max |gradient| <= gradient_tolerance * max(1, cost) (scale-free).
  double gradient_tolerance = 1e-12;
  // Stop when |step| <= step_tolerance * (|x| + step_tolerance).
  double step_tolerance = 1e-10;
  // Levenberg-Marquardt: the damped system is (H + lambda D) dx = -g with D = diag(H) clamped to
  // [min_diagonal, max_diagonal] (Marquardt's scaling, as in Ceres).
  double initial_lambda = 1e-4;
  double min_diagonal = 1e-6;
  double max_diagonal = 1e32;
  double max_lambda = 1e16;
  // More than this many consecutive rejected steps end the run (the state stays the best one).
  int max_consecutive_rejections = 20;
  int threads = 0;  // 0 = all hardware threads; 1 = the serial reference path
  // A graph needs one anchor per connected component; without fixed vertices or priors the
  // first vertex (lowest id) of each component is fixed (gauge freedom), and a warning says so.
  bool fix_unanchored_components = true;
  // Information matrices that are not positive definite are projected onto the nearest positive
  // definite matrix (eigenvalues clamped to min_information_eigen_ratio * the largest one).
  double min_information_eigen_ratio = 1e-9;
  // After solving, edges whose chi2 exceeds this are reported as suspect; <= 0 uses the 99.9 %
  // quantile of chi2 with the edge's degrees of freedom (16.27 for 3, 22.46 for 6).
  double suspect_chi2 = 0.0;

  // "" when valid, else the problem naming the field.
  std::string validate() const;
};

}  // namespace mapstation::posegraph
