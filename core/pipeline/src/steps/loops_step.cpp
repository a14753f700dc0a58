#include "loops_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/session/command.hpp"

namespace mapstation::pipeline {
namespace {

using registration::LoopCandidateOptions;
using session::Session;

double numberOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_number()) throw std::invalid_argument("loops option " + key + " must be a number");
  return value.get<double>();
}

std::size_t countOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_number_integer() || value.get<long long>() < 0) {
    throw std::invalid_argument("loops option " + key + " must be a non-negative integer");
  }
  return value.get<std::size_t>();
}

std::vector<double> listOption(const std::string& key, const nlohmann::json& value) {
  if (!value.is_array() || value.empty()) throw std::invalid_argument("loops option " + key + " must be a non-empty array of numbers");
  std::vector<double> out;
  for (const auto& v : value) out.push_back(numberOption(key, v));
  return out;
}

class LoopsStep : public Step {
 public:
  explicit LoopsStep(LoopCandidateOptions options) : options_(std::move(options)) {}

  std::string name() const override { return "loops"; }
  nlohmann::json options() const override { return loopsOptionsToJson(options_); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    // Scans with a pose, in session order; the time is the scan end when known.
    std::vector<registration::LoopScan> scans;
    std::vector<const session::Scan*> sources;
    for (const auto& scan : snapshot.scans) {
      const auto pose = scan.bestPose();
      if (!pose) continue;
      registration::LoopScan s;
      s.id = scan.id;
      s.pose = *pose;
      s.time = std::isfinite(scan.t_end) ? scan.t_end : scan.t_begin;
      scans.push_back(s);
      sources.push_back(&scan);
    }
    if (scans.size() < 2) {
      throw std::runtime_error("the session has " + std::to_string(scans.size()) +
                               " scans with a pose; loop proposal needs at least two (run odometry first)");
    }
    std::set<std::pair<std::int64_t, std::int64_t>> known;
    for (const auto& loop : snapshot.loop_closures) known.insert({std::min(loop.from, loop.to), std::max(loop.from, loop.to)});

    std::size_t dropped = 0;
    const auto load = [&](std::size_t i) {
      throwIfCancelled(progress);
      io::ReadReport report;
      auto cloud = io::readPointCloud(snapshot.resolve(sources[i]->file), &report);
      dropped += report.dropped_non_finite;
      return std::move(cloud.points);
    };
    const auto report_progress = [&](double fraction) {
      throwIfCancelled(progress);
      progress.report(fraction, "registering loop candidates");
    };
    registration::LoopProposalReport report;
    const auto candidates = registration::proposeLoopCandidates(scans, load, known, options_, &report, report_progress);

    std::vector<session::LoopClosure> loops = snapshot.loop_closures;
    session::LoopId next = snapshot.nextLoopId();
    double fitness_sum = 0.0;
    for (const auto& c : candidates) {
      session::LoopClosure loop;
      loop.id = next++;
      loop.from = c.from;
      loop.to = c.to;
      loop.measurement = c.T_from_to;
      loop.information = 0.5 * (c.information + c.information.transpose());  // exactly symmetric for the file
      loop.status = session::LoopStatus::Proposed;
      loop.origin = session::LoopOrigin::Auto;
      loop.fitness = std::clamp(c.fitness, 0.0, 1.0);
      loop.inlier_rmse = c.inlier_rmse;
      loop.method = c.method;
      loops.push_back(loop);
      fitness_sum += c.fitness;
    }

    StepResult out;
    if (!candidates.empty()) {
      session::SessionPatch patch;
      patch.loop_closures = std::move(loops);
      out.command = session::makePatchCommand("loops", std::move(patch));
    }
    char text[300];
    std::snprintf(text, sizeof text,
                  "%zu loop candidates proposed (%zu pairs within %.1f m, %zu already known, %zu low overlap, "
                  "%zu registrations failed, %zu below the fitness gate)",
                  candidates.size(), report.pairs_in_radius, options_.search_radius, report.already_known,
                  report.low_overlap, report.registration_failed, report.below_gate);
    out.summary.text = text;
    out.summary.figures = {
        {"scans_with_pose", scans.size()},
        {"pairs_in_radius", report.pairs_in_radius},
        {"already_known", report.already_known},
        {"low_overlap", report.low_overlap},
        {"registered", report.registered},
        {"registration_failed", report.registration_failed},
        {"below_gate", report.below_gate},
        {"proposed", candidates.size()},
        {"mean_fitness", candidates.empty() ? 0.0 : fitness_sum / static_cast<double>(candidates.size())},
        {"method", registration::registrationMethodName(options_.registration.method)},
        {"dropped_non_finite_points", dropped},
    };
    out.summary.timings = {{"read scans", report.loading_seconds}, {"registration", report.registration_seconds}};
    return out;
  }

 private:
  LoopCandidateOptions options_;
};

}  // namespace

LoopCandidateOptions loopsOptionsFromJson(const nlohmann::json& options) {
  if (!options.is_null() && !options.is_object()) throw std::invalid_argument("loops options must be a JSON object");
  LoopCandidateOptions o;
  if (options.is_object()) {
    for (const auto& [key, value] : options.items()) {
      auto& r = o.registration;
      if (key == "search_radius") o.search_radius = numberOption(key, value);
      else if (key == "min_time_separation") o.min_time_separation = numberOption(key, value);
      else if (key == "min_sequence_separation") o.min_sequence_separation = countOption(key, value);
      else if (key == "max_candidates_per_scan") o.max_candidates_per_scan = countOption(key, value);
      else if (key == "min_overlap") o.min_overlap = numberOption(key, value);
      else if (key == "overlap_distance") o.overlap_distance = numberOption(key, value);
      else if (key == "min_fitness") o.min_fitness = numberOption(key, value);
      else if (key == "max_inlier_rmse") o.max_inlier_rmse = numberOption(key, value);
      else if (key == "voxel_size") r.voxel_size = numberOption(key, value);
      else if (key == "min_range") r.min_range = numberOption(key, value);
      else if (key == "max_range") r.max_range = numberOption(key, value);
      else if (key == "correspondence_distances") r.icp.correspondence_distances = listOption(key, value);
      else if (key == "ndt_resolutions") r.ndt.resolutions = listOption(key, value);
      else if (key == "threads") r.threads = static_cast<int>(countOption(key, value));
      else if (key == "method") {
        const auto m = value.is_string() ? registration::registrationMethodFromName(value.get<std::string>()) : std::nullopt;
        if (!m) throw std::invalid_argument("loops option method must be \"icp\", \"plane-icp\" or \"ndt\"");
        r.method = *m;
      } else {
        throw std::invalid_argument("unknown loops option '" + key + "'");
      }
    }
  }
  // The NDT fitness gate is the ICP one, so both methods' fitness means the same thing.
  o.registration.ndt.inlier_distance = o.registration.icp.correspondence_distances.back();
  if (const std::string problem = o.validate(); !problem.empty()) throw std::invalid_argument("loops options: " + problem);
  return o;
}

nlohmann::json loopsOptionsToJson(const LoopCandidateOptions& o) {
  const auto& r = o.registration;
  return {
      {"search_radius", o.search_radius},
      {"min_time_separation", o.min_time_separation},
      {"min_sequence_separation", o.min_sequence_separation},
      {"max_candidates_per_scan", o.max_candidates_per_scan},
      {"min_overlap", o.min_overlap},
      {"overlap_distance", o.overlap_distance},
      {"min_fitness", o.min_fitness},
      {"max_inlier_rmse", o.max_inlier_rmse},
      {"method", registration::registrationMethodName(r.method)},
      {"voxel_size", r.voxel_size},
      {"min_range", r.min_range},
      {"max_range", r.max_range},
      {"correspondence_distances", r.icp.correspondence_distances},
      {"ndt_resolutions", r.ndt.resolutions},
      {"threads", r.threads},
  };
}

std::unique_ptr<Step> makeLoopsStep(const nlohmann::json& options) {
  return std::make_unique<LoopsStep>(loopsOptionsFromJson(options));
}

}  // namespace mapstation::pipeline
