// `mapstation info FILE...`: what a file holds, for every supported format and for sessions.
// It goes through the same readers as the pipeline, so it doubles as an input checker.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/evaluation/path_length.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/grid_map_io.hpp"
#include "mapstation/io/imu_io.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/io/posegraph_io.hpp"
#include "mapstation/io/scan_poses_io.hpp"
#include "mapstation/io/text_reader.hpp"
#include "mapstation/io/trajectory_io.hpp"
#include "mapstation/recording/bag.hpp"
#include "mapstation/session/plan_staleness.hpp"
#include "mapstation/session/session_backup.hpp"
#include "mapstation/session/hdmapping.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::app {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string boxText(const Eigen::AlignedBox3d& box) {
  if (box.isEmpty()) return "(none)";
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "[" << box.min().x() << ", " << box.min().y() << ", "
    << box.min().z() << "] .. [" << box.max().x() << ", " << box.max().y() << ", " << box.max().z() << "]";
  return s.str();
}

void line(const std::string& key, const std::string& value) {
  std::cout << "  " << key << ": " << value << "\n";
}

template <typename T>
std::string num(T v, int precision = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

// evaluation::pathLength over any list of records with a .pose.
template <class Poses>
double pathLengthOf(const Poses& poses) {
  geometry::Trajectory trajectory;
  for (const auto& p : poses) {
    geometry::StampedPose stamped;
    stamped.pose = p.pose;
    trajectory.push_back(stamped);
  }
  return evaluation::pathLength(trajectory);
}

void describeTrajectory(const fs::path& file) {
  const auto format = io::detectTrajectoryFormat(file);
  const auto trajectory = io::readTrajectory(file, format);
  Eigen::AlignedBox3d box;
  for (const auto& p : trajectory) box.extend(p.pose.translation());
  line("type", std::string("trajectory (") + io::trajectoryFormatName(format) + ")");
  line("poses", std::to_string(trajectory.size()));
  if (!trajectory.empty() && format != io::TrajectoryFormat::Kitti) {
    line("time span", num(trajectory.front().t, 6) + " .. " + num(trajectory.back().t, 6) + " s (" +
                          num(trajectory.back().t - trajectory.front().t) + " s)");
  }
  line("path length", num(evaluation::pathLength(trajectory)) + " m");
  line("bounds", boxText(box));
}

void describeImu(const fs::path& file) {
  io::ImuFormat format;
  const auto samples = io::readImu(file, &format);
  line("type", std::string("IMU (") +
                   (format == io::ImuFormat::HdmappingCsv ? "HDMapping CSV" : "whitespace t ax ay az wx wy wz") + ")");
  line("samples", std::to_string(samples.size()));
  if (samples.size() >= 2) {
    const double span = samples.back().t - samples.front().t;
    double max_gap = 0.0, mean_acc = 0.0;
    for (std::size_t i = 1; i < samples.size(); ++i) max_gap = std::max(max_gap, samples[i].t - samples[i - 1].t);
    for (const auto& s : samples) mean_acc += s.acc.norm() / samples.size();
    line("time span", num(samples.front().t, 6) + " .. " + num(samples.back().t, 6) + " s (" + num(span) + " s)");
    line("rate", num((samples.size() - 1) / span, 1) + " Hz (largest gap " + num(max_gap * 1e3, 1) + " ms)");
    line("mean |acc|", num(mean_acc, 4) + " m/s^2");
  }
}

void describeScanPoses(const fs::path& file) {
  const auto poses = io::readScanPoses(file);
  Eigen::AlignedBox3d box;
  for (const auto& p : poses) box.extend(p.pose.translation());
  line("type", "scan poses (" + lower(file.extension().string()).substr(1) + ")");
  line("scans", std::to_string(poses.size()));
  if (!poses.empty()) line("first scan", poses.front().file);
  line("path length", num(pathLengthOf(poses)) + " m");
  line("bounds", boxText(box));
}

void describePoseGraph(const fs::path& file) {
  const auto graph = io::readPoseGraph(file);
  const bool toro = lower(file.extension().string()) == ".graph";
  line("type", std::string("pose graph (") + (toro ? "TORO" : "g2o") + ", " +
                   (graph.dimension == 0 ? "empty" : std::to_string(graph.dimension) + "D") + ")");
  line("poses", std::to_string(graph.poseCount()));
  line("edges", std::to_string(graph.edgeCount()));
  const std::size_t vertices = graph.dimension == 2 ? graph.vertices2.size() : graph.vertices3.size();
  line("initial guess", vertices == 0 ? "none (no VERTEX lines)" : std::to_string(vertices) + " vertices");
  if (!graph.fixed.empty()) line("fixed", std::to_string(graph.fixed.size()));
  if (graph.ignored_lines > 0) line("ignored lines", std::to_string(graph.ignored_lines) + " (e.g. EQUIV)");
  Eigen::AlignedBox3d box;
  for (const auto& v : graph.vertices2) box.extend(Eigen::Vector3d(v.pose.x, v.pose.y, 0.0));
  for (const auto& v : graph.vertices3) box.extend(v.pose.translation());
  if (vertices > 0) line("bounds", boxText(box));
}

void describeGridMap(const fs::path& file) {
  io::ReadReport report;
  const auto yaml = io::readGridMapYaml(file);
  const auto grid = io::readGridMap(file, &report);
  const double cell = grid.resolution * grid.resolution;
  line("type", "grid map (ROS map_server, mode " + yaml.mode + ")");
  line("image", yaml.image + " (" + std::to_string(grid.width) + " x " + std::to_string(grid.height) + " cells)");
  line("resolution", num(grid.resolution, 4) + " m/cell");
  line("origin", "[" + num(grid.origin_x) + ", " + num(grid.origin_y) + ", " + num(grid.origin_yaw) + "]");
  line("free", num(grid.count(geometry::Occupancy::Free) * cell, 1) + " m^2");
  line("occupied", num(grid.count(geometry::Occupancy::Occupied) * cell, 1) + " m^2");
  line("unknown", num(grid.count(geometry::Occupancy::Unknown) * cell, 1) + " m^2");
  for (const auto& w : report.warnings) line("warning", w);
}

void describeSession(const session::Session& s, const std::string& type) {
  line("type", type);
  if (!s.name.empty()) line("name", s.name);
  line("folder", s.folder.string());
  line("scans", std::to_string(s.scans.size()));
  double t0 = INFINITY, t1 = -INFINITY;
  for (const auto& scan : s.scans) {
    if (std::isfinite(scan.t_begin)) t0 = std::min(t0, scan.t_begin);
    if (std::isfinite(scan.t_end)) t1 = std::max(t1, scan.t_end);
  }
  if (t0 <= t1) line("time span", num(t0, 3) + " .. " + num(t1, 3) + " s (" + num(t1 - t0) + " s)");
  for (auto set : {session::PoseSet::Initial, session::PoseSet::Odometry, session::PoseSet::Optimized,
                   session::PoseSet::Refined}) {
    const auto n = std::count_if(s.scans.begin(), s.scans.end(), [&](const auto& scan) { return scan.pose(set).has_value(); });
    line(std::string(session::poseSetName(set)) + " poses", std::to_string(n));
  }
  line("imu", s.imu_file.empty() ? "none" : s.imu_file);
  line("pose-graph edges", std::to_string(s.edges.size()));
  line("loop closures", std::to_string(s.countLoops(session::LoopStatus::Proposed)) + " proposed, " +
                            std::to_string(s.countLoops(session::LoopStatus::Accepted)) + " accepted, " +
                            std::to_string(s.countLoops(session::LoopStatus::Rejected)) + " rejected");
  line("grid map", s.grid_map.empty() ? "none" : s.grid_map);
  line("plan", s.plan.empty() ? "none" : s.plan);
  // Plan staleness (#18): made from the grid as it is now? Its collisions against it.
  if (!s.plan.empty() && !s.grid_map.empty()) line("plan status", session::checkSessionPlan(s).summary());
  std::string keys;
  for (const auto& [k, v] : s.settings.items()) keys += (keys.empty() ? "" : ", ") + k;
  line("settings", keys.empty() ? "(defaults)" : keys);
}

// Text files share extensions (.txt, .csv); tell them apart by their first data line.
enum class TextKind { Imu, Trajectory, BalmPoses, PoseGraph, Matrix4 };

TextKind classifyText(const fs::path& file) {
  io::TextReader reader(file);
  std::string l;
  while (reader.next(l)) {
    if (io::isBlankOrComment(l)) continue;
    const std::string low = lower(l);
    if (low.find("gyrox") != std::string::npos) return TextKind::Imu;
    if (low.rfind("vertex", 0) == 0 || low.rfind("edge", 0) == 0) return TextKind::PoseGraph;
    if (low.find_first_of("abcdfghijklmnopqrstuvwxyz") != std::string::npos) return TextKind::Trajectory;  // headers
    const auto commas = io::splitFields(l, ',');
    if (commas.size() == 5 && commas.back().empty()) return TextKind::BalmPoses;  // "r0,r1,r2,t," rows
    const auto tokens = io::splitTokens(l, " \t,");
    if (tokens.size() == 4) return TextKind::Matrix4;
    return tokens.size() == 7 ? TextKind::Imu : TextKind::Trajectory;
  }
  io::fail(file, "the file holds no data lines");
}

void describeBalm(const fs::path& file) {
  const auto poses = io::readBalmPoses(file);
  line("type", "poses (BALM alidarPose.csv: 3x4 [R|t] + timestamp per pose)");
  line("poses", std::to_string(poses.size()));
  if (!poses.empty()) line("time span", num(poses.front().t, 3) + " .. " + num(poses.back().t, 3) + " s");
  line("path length", num(pathLengthOf(poses)) + " m");
}

// A rigid transform written as a 4x4 matrix (e.g. a registration result T_target_source).
void describeMatrix(const fs::path& file) {
  io::TextReader reader(file);
  Eigen::Matrix4d m;
  int row = 0;
  for (std::string l; row < 4 && reader.next(l);) {
    if (io::isBlankOrComment(l)) continue;
    const auto tokens = io::splitTokens(l, " \t,");
    if (tokens.size() != 4) reader.fail("expected 4 numbers in row " + std::to_string(row + 1) + " of a 4x4 matrix");
    for (int c = 0; c < 4; ++c) m(row, c) = reader.toDouble(tokens[c], "matrix entry");
    ++row;
  }
  if (row != 4) io::fail(file, "expected 4 rows of a 4x4 matrix, found " + std::to_string(row));
  const geometry::Pose3 T(m);
  line("type", "rigid transform (4x4 matrix)");
  line("translation", "[" + num(m(0, 3), 4) + ", " + num(m(1, 3), 4) + ", " + num(m(2, 3), 4) + "] (" +
                          num(T.translation().norm(), 4) + " m)");
  line("rotation", num(geometry::rotationAngle(m.topLeftCorner<3, 3>()) * 180.0 / M_PI, 4) + " deg");
  line("is rigid", geometry::isValidPose(T, 1e-4) ? "yes" : "no (rotation block not orthonormal)");
}

void describeRecording(const fs::path& path) {
  const auto bag = recording::openBag(path);
  std::istringstream lines(recording::describeBag(*bag));
  for (std::string l; std::getline(lines, l);) std::cout << "  " << l << "\n";
}

void describe(const fs::path& file, const io::CloudReadOptions& cloud_options) {
  const std::string ext = lower(file.extension().string());
  const bool is_folder = fs::is_directory(file);
  if (ext == ".bag" || ext == ".db3" || ext == ".mcap" ||
      (is_folder && !fs::exists(file / session::kSessionFileName) && recording::looksLikeBag(file))) {
    describeRecording(file);
  } else if (is_folder || file.filename() == session::kSessionFileName) {
    describeSession(session::loadSession(file), "MapStation session");
  } else if (ext == ".mjs") {
    describeSession(session::importHdmappingSession(file), "HDMapping session");
  } else if (ext == ".pcd" || ext == ".ply" || ext == ".las" || ext == ".laz" || ext == ".bin") {
    const auto info = io::describePointCloud(file, cloud_options);
    std::istringstream lines(info.summary());
    for (std::string l; std::getline(lines, l);) std::cout << "  " << l << "\n";
  } else if (ext == ".g2o" || ext == ".graph") {
    describePoseGraph(file);
  } else if (ext == ".reg" || ext == ".mri" || ext == ".mrp") {
    describeScanPoses(file);
  } else if (ext == ".yaml" || ext == ".yml") {
    describeGridMap(file);
  } else if (ext == ".txt" || ext == ".csv" || ext == ".tum" || ext == ".kitti" || ext.empty()) {
    switch (classifyText(file)) {
      case TextKind::Imu: describeImu(file); break;
      case TextKind::BalmPoses: describeBalm(file); break;
      case TextKind::PoseGraph: describePoseGraph(file); break;
      case TextKind::Matrix4: describeMatrix(file); break;
      case TextKind::Trajectory: describeTrajectory(file); break;
    }
  } else {
    io::fail(file, "unknown file type '" + ext +
                       "' (known: session folder, .mjs, .pcd .ply .las .laz .bin, .bag .db3 .mcap or a ROS 2 bag "
                       "folder, .g2o .graph, .reg .mri .mrp, .yaml, .txt .csv .tum trajectories and IMU)");
  }
}

int run(const std::vector<std::string>& args);

// The flags, writing into `cloud_options` and `files` (declared once for parsing and the usage text).
Flags infoFlags(io::CloudReadOptions& cloud_options, std::vector<fs::path>& files) {
  Flags f;
  f.positionals(&files);
  f.custom("--bin-layout", FlagKind::String, "L", "KITTI .bin records: xyzi (16 bytes, default) or xyz (12 bytes)",
           [&cloud_options](const std::string& v) -> std::string {
             if (v == "xyzi") cloud_options.kitti_layout = io::KittiBinLayout::XyzIntensity;
             else if (v == "xyz") cloud_options.kitti_layout = io::KittiBinLayout::Xyz;
             else return "--bin-layout must be xyzi or xyz, not '" + v + "'";
             return {};
           });
  return f;
}

std::string infoUsage() {
  io::CloudReadOptions unused;
  std::vector<fs::path> files;
  return "usage: mapstation info [--bin-layout xyzi|xyz] FILE...\n"
         "  Prints the type, counts, bounds, time span and fields of each file; a session folder (or its\n"
         "  session.json) shows scans, pose sets, edges and loop closures by status; a recording (.bag,\n"
         "  .db3, .mcap or a ROS 2 bag folder) its format, time span and topics.\n" +
         infoFlags(unused, files).help();
}

const Command kInfo{"info", "what a file holds (clouds, recordings, trajectories, IMU, pose graphs, grid maps, sessions)",
                    infoUsage(), run};

int run(const std::vector<std::string>& args) {
  io::CloudReadOptions cloud_options;
  std::vector<fs::path> files;
  if (const std::string problem = infoFlags(cloud_options, files).parse(args); !problem.empty()) {
    return usageError(kInfo, problem);
  }
  if (files.empty()) return usageError(kInfo, "no FILE given");
  int status = 0;
  for (const auto& f : files) {
    std::cout << f.string() << "\n";
    try {
      describe(f, cloud_options);
    } catch (const io::IoError& e) {
      // A corrupt session.json beside a readable session.json.bak: the error says so (#18).
      const bool session_file = fs::path(e.file()).filename() == session::kSessionFileName;
      std::cerr << "mapstation info: error: " << (session_file ? session::withBackupHint(e.what(), e.file()) : e.what()) << "\n";
      status = 1;
    } catch (const std::exception& e) {
      std::cerr << "mapstation info: error: " << e.what() << "\n";
      status = 1;
    }
  }
  return status;
}

const bool registered = registerCommand(kInfo);

}  // namespace
}  // namespace mapstation::app
