#include "ceres_peer.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <map>

#include "mapstation/posegraph/information.hpp"

namespace mapstation::posegraph::bench {
namespace {

// g2o's EdgeSE3 error e = (t_E, vec(q_E)), E = Z^-1 Ti^-1 Tj, q_E with w >= 0; whitened by the
// upper Cholesky factor U of Omega (Omega = U'U), so |U e|^2 = e' Omega e.
struct Se3Error {
  Se3Error(const Pose3& Z, const Matrix6d& omega)
      : q_zi(Eigen::Quaterniond(Z.linear()).conjugate()), t_zi(Z.inverse().translation()),
        U(omega.llt().matrixU()) {}

  template <typename T>
  bool operator()(const T* ti, const T* qi, const T* tj, const T* qj, T* r) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const V> pi(ti), pj(tj);
    const Eigen::Map<const Q> Qi(qi), Qj(qj);
    const Q qi_inv = Qi.conjugate();
    const Q q_a = qi_inv * Qj;
    const V t_a = qi_inv * (pj - pi);
    const Q q_e = q_zi.template cast<T>() * q_a;
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = q_zi.template cast<T>() * t_a + t_zi.template cast<T>();
    const T sign = q_e.w() < T(0) ? T(-1) : T(1);
    e.template tail<3>() = sign * q_e.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(r);
    out = U.template cast<T>() * e;
    return true;
  }
  Eigen::Quaterniond q_zi;
  Eigen::Vector3d t_zi;
  Matrix6d U;
};

template <typename T>
T wrapAngle(const T& a) {
  const T two_pi(2.0 * M_PI);
  return a - two_pi * ceres::floor((a + T(M_PI)) / two_pi);
}

// g2o's EdgeSE2 error (t_E, wrap(theta_E)).
struct Se2Error {
  Se2Error(const Pose2& Z, const Eigen::Matrix3d& omega) : Z_inv(Z.inverse()), U(omega.llt().matrixU()) {}
  template <typename T>
  bool operator()(const T* xi, const T* xj, T* r) const {
    const T ci = ceres::cos(xi[2]), si = ceres::sin(xi[2]);
    const T dx = xj[0] - xi[0], dy = xj[1] - xi[1];
    const T ax = ci * dx + si * dy, ay = -si * dx + ci * dy;
    const T cz(std::cos(Z_inv.theta)), sz(std::sin(Z_inv.theta));
    Eigen::Matrix<T, 3, 1> e;
    e[0] = cz * ax - sz * ay + T(Z_inv.x);
    e[1] = sz * ax + cz * ay + T(Z_inv.y);
    e[2] = wrapAngle(T(Z_inv.theta) + xj[2] - xi[2]);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(r);
    out = U.template cast<T>() * e;
    return true;
  }
  Pose2 Z_inv;
  Eigen::Matrix3d U;
};

// LM with sparse normal Cholesky on SuiteSparse (CHOLMOD), Ceres' other settings at their defaults.
void solve(ceres::Problem& problem, int max_iterations, double function_tolerance, int threads, CeresRun& run) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = function_tolerance;
  options.num_threads = threads;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  run.seconds = summary.total_time_in_seconds;
  run.iterations = static_cast<int>(summary.iterations.size()) - 1;
  run.termination = ceres::TerminationTypeToString(summary.termination_type) + std::string(": ") + summary.message;
  run.threads_used = summary.num_threads_used;
}

}  // namespace

CeresRun solveWithCeres(const Graph& graph, const Values& initial, int max_iterations, double function_tolerance,
                        int threads) {
  ceres::Problem problem;
  CeresRun run;
  // The same gauge as ours: the file's fixed vertices, else the first vertex.
  const bool any_fixed = graph.fixedCount() > 0;
  if (graph.dimension == 3) {
    std::map<VertexId, std::array<double, 7>> x;  // t (3), q (x, y, z, w: Eigen's order)
    for (const auto& [id, T] : initial.poses3) {
      const Eigen::Quaterniond q(T.linear());
      x[id] = {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w()};
    }
    ceres::Manifold* quaternion = new ceres::EigenQuaternionManifold;  // owned by the problem
    for (const Edge3& e : graph.edges3) {
      auto* cost = new ceres::AutoDiffCostFunction<Se3Error, 6, 3, 4, 3, 4>(
          new Se3Error(e.measurement, nearestPositiveDefinite<6>(e.information)));
      double* a = x.at(e.from).data();
      double* b = x.at(e.to).data();
      problem.AddResidualBlock(cost, nullptr, a, a + 3, b, b + 3);
    }
    for (auto& [id, v] : x) {
      if (problem.HasParameterBlock(v.data() + 3)) problem.SetManifold(v.data() + 3, quaternion);
    }
    for (const auto& [id, fixed] : graph.vertices) {
      if (fixed || (!any_fixed && id == graph.vertices.begin()->first)) {
        problem.SetParameterBlockConstant(x.at(id).data());
        problem.SetParameterBlockConstant(x.at(id).data() + 3);
      }
    }
    solve(problem, max_iterations, function_tolerance, threads, run);
    for (const auto& [id, v] : x) {
      run.values.poses3[id] = geometry::makePose(Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix(),
                                                 Eigen::Vector3d(v[0], v[1], v[2]));
    }
  } else {
    std::map<VertexId, std::array<double, 3>> x;
    for (const auto& [id, p] : initial.poses2) x[id] = {p.x, p.y, p.theta};
    for (const Edge2& e : graph.edges2) {
      auto* cost = new ceres::AutoDiffCostFunction<Se2Error, 3, 3, 3>(
          new Se2Error(e.measurement, nearestPositiveDefinite<3>(e.information)));
      problem.AddResidualBlock(cost, nullptr, x.at(e.from).data(), x.at(e.to).data());
    }
    for (const auto& [id, fixed] : graph.vertices) {
      if (fixed || (!any_fixed && id == graph.vertices.begin()->first)) problem.SetParameterBlockConstant(x.at(id).data());
    }
    solve(problem, max_iterations, function_tolerance, threads, run);
    for (const auto& [id, v] : x) run.values.poses2[id] = Pose2(v[0], v[1], geometry::normalizeAngle(v[2]));
  }
  return run;
}

}  // namespace mapstation::posegraph::bench
