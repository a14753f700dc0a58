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
    icp.setMaxCorrespondenceDistance(s.max_correspondence_distance);
    icp.setMaximumIterations(s.max_iterations);
    icp.setTransformationEpsilon(1e-8);
    pcl::PointCloud<pcl::PointNormal> aligned;
    const auto t = Clock::now();
    icp.align(aligned, init);
    run.registration_ms = msSince(t);
    run.converged = icp.hasConverged();
    result = icp.getFinalTransformation();
  } else {
    pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>::Ptr reg;
    if (method == PclMethod::Icp) {
      auto icp = pcl::make_shared<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      icp->setMaxCorrespondenceDistance(s.max_correspondence_distance);
      icp->setMaximumIterations(s.max_iterations);
      icp->setTransformationEpsilon(1e-8);
      reg = icp;
    } else if (method == PclMethod::Ndt) {
      auto ndt = pcl::make_shared<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>>();
      ndt->setTransformationEpsilon(s.ndt_transformation_epsilon);
      ndt->setStepSize(s.ndt_step_size);
      ndt->setResolution(static_cast<float>(s.ndt_resolution));
      ndt->setMaximumIterations(s.ndt_max_iterations);
      reg = ndt;
    } else {
      auto gicp = pcl::make_shared<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      gicp->setMaxCorrespondenceDistance(s.max_correspondence_distance);
      gicp->setMaximumIterations(s.max_iterations);
      gicp->setTransformationEpsilon(1e-8);
      reg = gicp;
    }
    reg->setInputSource(src);
    reg->setInputTarget(tgt);
    pcl::PointCloud<pcl::PointXYZ> aligned;
    const auto t = Clock::now();
    reg->align(aligned, init);
    run.registration_ms = msSince(t);
    run.converged = reg->hasConverged();
    result = reg->getFinalTransformation();
  }
  run.total_ms = msSince(start);
  run.T_target_source.matrix() = result.cast<double>();
  run.T_target_source = geometry::orthonormalized(run.T_target_source);
  run.source_downsampled = fromPcl(*src);
  run.target_downsampled = fromPcl(*tgt);
  return run;
}

}  // namespace mapstation::bench
