#pragma once
// The PCL peers of the registration benchmark behind a plain interface, so PCL's headers stay in
// pcl_peers.cpp (one translation unit) and the benchmark itself compiles fast.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::bench {

enum class PclMethod { Icp, IcpWithNormals, Ndt, Gicp };
const char* pclMethodName(PclMethod method);  // "pcl-icp", "pcl-icp-normals", "pcl-ndt", "pcl-gicp"

struct PclSettings {
  double voxel_size = 0.25;              // pcl::VoxelGrid leaf; 0 = no downsampling
  // ICP / ICP-with-normals / GICP: align() is run once per distance, coarse to fine, each run
  // starting from the last one's result (PCL's solvers take one distance, so a schedule is a chain).
  std::vector<double> correspondence_distances = {0.5};
  int max_iterations = 64;               // per run of the chain
  int normal_neighbours = 10;            // IcpWithNormals (pcl::NormalEstimationOMP)
  // NDT cell sizes, coarse to fine, chained like the ICP distances (one entry: one run).
  std::vector<double> ndt_resolutions = {1.0};
  double ndt_step_size = 0.1;
  double ndt_transformation_epsilon = 0.01;
  int ndt_max_iterations = 35;
  int threads = 1;                       // only the normal estimation has a thread option in PCL 1.13
  std::string describe() const;          // one line for the benchmark's settings block
};

struct PclRun {
  geometry::Pose3 T_target_source = geometry::Pose3::Identity();
  bool converged = false;  // hasConverged() of every run of the chain
  int runs = 0;
  std::size_t source_points = 0, target_points = 0;  // after PCL's own downsampling
  double total_ms = 0.0;         // downsampling + normals + align
  double registration_ms = 0.0;  // align() only
  std::vector<Eigen::Vector3d> source_downsampled, target_downsampled;  // for the common fitness
};

PclRun runPcl(PclMethod method, const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
              const geometry::Pose3& guess, const PclSettings& settings);

}  // namespace mapstation::bench
