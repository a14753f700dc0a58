// PCL's registration classes run the way their tutorials and tests use them. PCL is used only here.
#include "pcl_peers.hpp"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace mapstation::bench {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const std::vector<Eigen::Vector3d>& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return cloud;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr downsample(const pcl::PointCloud<pcl::PointXYZ>::Ptr& in, double leaf) {
  if (!(leaf > 0.0)) return in;
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
  grid.setInputCloud(in);
  grid.filter(*out);
  return out;
}

pcl::PointCloud<pcl::PointNormal>::Ptr withNormals(const pcl::PointCloud<pcl::PointXYZ>::Ptr& in, int k, int threads) {
  pcl::PointCloud<pcl::Normal> normals;
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(threads));
  ne.setInputCloud(in);
  ne.setKSearch(k);
  ne.compute(normals);
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  pcl::concatenateFields(*in, normals, *out);
  return out;
}

std::vector<Eigen::Vector3d> fromPcl(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) out.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace

const char* pclMethodName(PclMethod method) {
  switch (method) {
    case PclMethod::Icp: return "pcl-icp";
    case PclMethod::IcpWithNormals: return "pcl-icp-normals";
    case PclMethod::Ndt: return "pcl-ndt";
    case PclMethod::Gicp: return "pcl-gicp";
  }
  return "?";
}

std::string PclSettings::describe() const {
  const auto list = [](const std::vector<double>& v) {
    std::string out;
    for (double d : v) {
      char n[32];
      std::snprintf(n, sizeof n, "%s%g", out.empty() ? "" : ",", d);
      out += n;
    }
    return out;
  };
  char text[400];
  std::snprintf(text, sizeof text,
                "voxel %.2f, icp/gicp distances %s (one align() each, chained), %d iterations per run, "
                "transformation epsilon 1e-8; ndt resolutions %s (chained), step %.3g, epsilon %.3g, %d iterations",
                voxel_size, list(correspondence_distances).c_str(), max_iterations, list(ndt_resolutions).c_str(),
                ndt_step_size, ndt_transformation_epsilon, ndt_max_iterations);
  return text;
}

namespace {

// Runs `align` once per stage value from the previous result; converged when every run was.
template <typename Reg, typename Cloud, typename Configure>
Eigen::Matrix4f chain(Reg& reg, const std::vector<double>& stages, const Eigen::Matrix4f& init, Configure configure,
                      PclRun& run) {
  Cloud aligned;
  Eigen::Matrix4f T = init;
  run.converged = true;
  const auto t = Clock::now();
  for (double stage : stages) {
    configure(stage);
    reg.align(aligned, T);
    run.converged = run.converged && reg.hasConverged();
    ++run.runs;
    T = reg.getFinalTransformation();
  }
  run.registration_ms = msSince(t);
  return T;
}

}  // namespace

PclRun runPcl(PclMethod method, const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
              const geometry::Pose3& guess, const PclSettings& s) {
  const auto src_raw = toPcl(source);
  const auto tgt_raw = toPcl(target);
  const Eigen::Matrix4f init = guess.matrix().cast<float>();
  PclRun run;
  const auto start = Clock::now();
  const auto src = downsample(src_raw, s.voxel_size);
  const auto tgt = downsample(tgt_raw, s.voxel_size);
  run.source_points = src->size();
  run.target_points = tgt->size();
  Eigen::Matrix4f result = init;
  if (method == PclMethod::IcpWithNormals) {
    const auto src_n = withNormals(src, s.normal_neighbours, s.threads);
    const auto tgt_n = withNormals(tgt, s.normal_neighbours, s.threads);
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    icp.setInputSource(src_n);
    icp.setInputTarget(tgt_n);
    icp.setMaximumIterations(s.max_iterations);
    icp.setTransformationEpsilon(1e-8);
    result = chain<decltype(icp), pcl::PointCloud<pcl::PointNormal>>(
        icp, s.correspondence_distances, init, [&](double d) { icp.setMaxCorrespondenceDistance(d); }, run);
  } else if (method == PclMethod::Ndt) {
    pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
    ndt.setTransformationEpsilon(s.ndt_transformation_epsilon);
    ndt.setStepSize(s.ndt_step_size);
    ndt.setMaximumIterations(s.ndt_max_iterations);
    ndt.setInputSource(src);
    ndt.setInputTarget(tgt);
    result = chain<decltype(ndt), pcl::PointCloud<pcl::PointXYZ>>(
        ndt, s.ndt_resolutions, init, [&](double r) { ndt.setResolution(static_cast<float>(r)); }, run);
  } else if (method == PclMethod::Icp) {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setMaximumIterations(s.max_iterations);
    icp.setTransformationEpsilon(1e-8);
    icp.setInputSource(src);
    icp.setInputTarget(tgt);
    result = chain<decltype(icp), pcl::PointCloud<pcl::PointXYZ>>(
        icp, s.correspondence_distances, init, [&](double d) { icp.setMaxCorrespondenceDistance(d); }, run);
  } else {
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setMaximumIterations(s.max_iterations);
    gicp.setTransformationEpsilon(1e-8);
    gicp.setInputSource(src);
    gicp.setInputTarget(tgt);
    result = chain<decltype(gicp), pcl::PointCloud<pcl::PointXYZ>>(
        gicp, s.correspondence_distances, init, [&](double d) { gicp.setMaxCorrespondenceDistance(d); }, run);
  }
  run.total_ms = msSince(start);
  run.T_target_source.matrix() = result.cast<double>();
  run.T_target_source = geometry::orthonormalized(run.T_target_source);
  run.source_downsampled = fromPcl(*src);
  run.target_downsampled = fromPcl(*tgt);
  return run;
}

}  // namespace mapstation::bench
