// `mapstation register`: registers one point cloud onto another and prints T_target_source.
// Only flag parsing lives here; the registration is core/registration, the readers core/io.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/pipeline/registration_report.hpp"
#include "mapstation/registration/register_clouds.hpp"
#include "mapstation/registration/transform_file.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation register SOURCE TARGET [--method icp|plane-icp|ndt] [--init T.txt] [--voxel 0.25]\n"
    "                           [--schedule M,M,...] [--threads N] [-o T.txt] [--json F]\n"
    "\n"
    "Registers the SOURCE cloud onto the TARGET cloud (PCD, PLY, LAS or KITTI .bin) and prints\n"
    "T_target_source, the 4x4 matrix that maps source points into the target frame, with the\n"
    "fitness (share of source points within the final correspondence distance), the inlier RMSE,\n"
    "the iterations and the time. Both methods run coarse to fine: NDT over cells of 2, 1 and 0.5 m\n"
    "(on dense scans the coarse ones catch a guess about 1 m / 10 deg off; sparse, little-overlapping\n"
    "scans need a closer guess or plane-icp), ICP over correspondence\n"
    "distances of 1.5 and 0.5 m; a failure names the stage that failed.\n";
const char* const kExitCodes =
    "Exit codes: 0 registered, 1 unreadable input or a failed registration (the reason is printed),\n"
    "2 bad usage.";

const Command& registerCommand_();

struct RegisterArguments {
  std::vector<std::string> clouds;
  std::string init, output, json;
  std::vector<double> schedule;  // empty: the method's default
  registration::RegistrationOptions options;
};

// The flags, writing into `out` (declared once for parsing and the usage text).
Flags registerFlags(RegisterArguments& out) {
  Flags f;
  f.positionals(&out.clouds);
  f.choice("--method", "NAME", "icp (point-to-point), plane-icp (point-to-plane, default) or ndt",
           "icp, plane-icp, ndt", registration::registrationMethodFromName, &out.options.method, "method");
  f.path("--init", "T.txt",
         "initial guess of T_target_source: a text file of 16 numbers (4x4, row by row);\n"
         "default identity",
         &out.init);
  f.number("--voxel", "M", "voxel size of the downsampling in metres, default 0.25 (0 keeps every point)",
           &out.options.voxel_size, FlagBounds::atLeast(0.0));
  f.custom("--schedule", FlagKind::String, "M,M,...",
           "coarse-to-fine stages in metres, coarse first: NDT cell sizes (default 2,1,0.5) or\n"
           "ICP correspondence distances (default 1.5,0.5); the last one is the finest",
           [&out](const std::string& value) -> std::string {
             out.schedule.clear();
             std::size_t start = 0;
             while (start <= value.size()) {
               const std::size_t comma = std::min(value.find(',', start), value.size());
               const std::string item = value.substr(start, comma - start);
               char* end = nullptr;
               const double m = std::strtod(item.c_str(), &end);
               if (item.empty() || end != item.c_str() + item.size() || !(m > 0.0) || !std::isfinite(m)) {
                 return "--schedule needs positive numbers separated by commas, got '" + value + "'";
               }
               if (!out.schedule.empty() && m > out.schedule.back()) {
                 return "--schedule goes coarse to fine: each stage at most the one before, got '" + value + "'";
               }
               out.schedule.push_back(m);
               start = comma + 1;
             }
             return {};
           });
  f.integer<int>("--threads", "N", "worker threads, default 1 (0 = all cores); results do not depend on it",
                 &out.options.threads, FlagBounds::atLeast(0.0));
  f.path("-o", "FILE", "also write T_target_source to FILE (same 16-number format as --init)", &out.output);
  f.path("--json", "F", "also write the result as JSON (T_target_source, status, fitness, ...)", &out.json);
  return f;
}

std::string registerUsage() {
  RegisterArguments unused;
  return kSynopsis + registerFlags(unused).help() + "\n" + kExitCodes;
}

std::string parseArguments(const std::vector<std::string>& args, RegisterArguments& out) {
  if (std::string problem = registerFlags(out).parse(args); !problem.empty()) return problem;
  if (out.clouds.size() != 2) {
    return "expected SOURCE and TARGET, got " + std::to_string(out.clouds.size()) + " cloud file" +
           (out.clouds.size() == 1 ? "" : "s");
  }
  if (!out.schedule.empty()) {
    if (out.options.method == registration::RegistrationMethod::Ndt) {
      out.options.ndt.resolutions = out.schedule;
    } else {
      out.options.icp.correspondence_distances = out.schedule;
    }
  }
  // NDT's fitness uses the same gate as ICP's final correspondence distance.
  out.options.ndt.inlier_distance = out.options.icp.correspondence_distances.back();
  if (const std::string problem = out.options.validate(); !problem.empty()) return problem;
  return {};
}

int runRegister(const std::vector<std::string>& args) {
  RegisterArguments a;
  if (const std::string problem = parseArguments(args, a); !problem.empty()) {
    return usageError(registerCommand_(), problem);
  }
  geometry::Pose3 guess = geometry::Pose3::Identity();
  if (!a.init.empty()) guess = registration::readTransformFile(a.init);
  const geometry::PointCloud source = io::readPointCloud(a.clouds[0]);
  const geometry::PointCloud target = io::readPointCloud(a.clouds[1]);
  const registration::RegistrationResult r = registration::registerClouds(source.points, target.points, guess, a.options);
  if (!r.usable()) {
    std::cerr << "mapstation register: error: " << a.clouds[0] << " onto " << a.clouds[1] << ": "
              << registration::registrationStatusName(r.status) << ": " << r.message << "\n";
    return 1;
  }
  std::cout << "T_target_source (maps " << a.clouds[0] << " points into the frame of " << a.clouds[1] << "):\n";
  for (int row = 0; row < 4; ++row) {
    char line[160];
    const auto& M = r.T_target_source.matrix();
    std::snprintf(line, sizeof line, "  %12.8f %12.8f %12.8f %12.8f\n", M(row, 0), M(row, 1), M(row, 2), M(row, 3));
    std::cout << line;
  }
  char figures[400];
  std::snprintf(figures, sizeof figures,
                "method       %s (%s)\nfitness      %.4f (%zu of %zu source points within %.2f m), inlier rmse %.4f m\n"
                "iterations   %d\ntime         %.1f ms (%.1f preprocessing + %.1f registration), %d thread%s\n"
                "points       %zu source, %zu target after %.3f m voxels\n",
                r.method.c_str(), registration::registrationStatusName(r.status), r.fitness, r.inliers,
                r.source_points, a.options.icp.correspondence_distances.back(), r.inlier_rmse, r.iterations,
                r.preprocessing_ms + r.registration_ms, r.preprocessing_ms, r.registration_ms, r.threads_used,
                r.threads_used == 1 ? "" : "s", r.source_points, r.target_points, a.options.voxel_size);
  std::cout << figures;
  if (!a.output.empty()) {
    io::writeFileAtomically(a.output, registration::transformText(r.T_target_source));
    std::cout << "wrote " << a.output << "\n";
  }
  if (!a.json.empty()) {
    io::writeFileAtomically(a.json, pipeline::registrationReportJson(r, a.clouds[0], a.clouds[1], a.options).dump(2) + "\n");
    std::cout << "wrote " << a.json << "\n";
  }
  return 0;
}

const Command& registerCommand_() {
  static const Command command{"register", "register one point cloud onto another (ICP, point-to-plane ICP, NDT)",
                               registerUsage(), runRegister};
  return command;
}

const bool registered = registerCommand(registerCommand_());

}  // namespace
}  // namespace mapstation::app
