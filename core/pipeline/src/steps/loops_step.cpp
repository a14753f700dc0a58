#include "loops_step.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "loops_verdicts.hpp"
#include "sweep_fractions.hpp"
#include "mapstation/geometry/sweep_deskew.hpp"
#include "mapstation/io/point_cloud_io.hpp"
#include "mapstation/session/command.hpp"
#include "mapstation/session/point_deletions.hpp"

namespace mapstation::pipeline {
namespace {

using session::Session;

constexpr const char* kScanContext = "scan-context";  // the source tag of place-recognition pairs

class LoopsStep : public Step {
 public:
  LoopsStep(LoopsStepOptions options, GuessedPairSource guess) : options_(std::move(options)), guess_(std::move(guess)) {}

  std::string name() const override { return "loops"; }
  nlohmann::json options() const override { return loopsOptionsToJson(options_); }

  StepResult run(const Session& snapshot, Progress& progress) override {
    // Scans with a pose, in session order; the time is the scan end when known.
    std::vector<registration::LoopScan> scans;
    std::vector<const session::Scan*> sources, previous;
    const session::Scan* last = nullptr;
    for (const auto& scan : snapshot.scans) {
      const session::Scan* before = last;
      last = &scan;
      const auto pose = scan.bestPose();
      if (!pose) continue;
      registration::LoopScan s;
      s.id = scan.id;
      s.pose = *pose;
      s.time = std::isfinite(scan.t_end) ? scan.t_end : scan.t_begin;
      scans.push_back(s);
      sources.push_back(&scan);
      previous.push_back(before);
    }
    if (scans.size() < 2) {
      throw std::runtime_error("the session has " + std::to_string(scans.size()) +
                               " scans with a pose; loop proposal needs at least two (run odometry first)");
    }
    std::vector<registration::KnownLoop> known;
    for (const auto& loop : snapshot.loop_closures) {
      known.push_back({loop.from, loop.to, loop.status == session::LoopStatus::Rejected});
    }

    std::size_t dropped = 0, deskewed = 0;
    const registration::LoopCloudLoader load = [&](std::size_t i) {
      throwIfCancelled(progress);
      io::ReadReport report;
      auto cloud = session::readScanCloud(snapshot, *sources[i], &report);  // less the crop edits
      dropped += report.dropped_non_finite;
      // Raw sweeps are deskewed with the poses of consecutive scans (a turning robot smears a
      // sweep by metres at 20 m: the same place seen twice would not match).
      const session::Scan* before = previous[i];
      const auto before_pose = before ? before->bestPose() : std::nullopt;
      const std::vector<float> fraction =
          options_.deskew && before_pose ? sweepFractions(*sources[i], before, cloud) : std::vector<float>{};
      if (!fraction.empty()) {
        ++deskewed;
        return geometry::deskewToSweepEnd(cloud.points, fraction, *before_pose, scans[i].pose);
      }
      return std::move(cloud.points);
    };
    // Place recognition, when on, takes the first 30 % of the step, the proposal the rest.
    SubProgress recognition_progress(progress, 0.0, 0.3);
    SubProgress proposal_progress(progress, options_.place_recognition ? 0.3 : 0.0, 1.0);
    std::vector<registration::GuessedPair> guessed = guess_ ? guess_(scans, load) : std::vector<registration::GuessedPair>{};
    // Place recognition: revisits whatever the drift of the positions and headings.
    registration::PlaceRecognitionReport recognition;
    std::size_t recognized = 0;
    if (options_.place_recognition) {
      // The scans described: one every place_recognition_spacing metres of path.
      std::vector<std::size_t> described;
      std::vector<registration::LoopScan> described_scans;
      double path = 0.0;
      for (std::size_t i = 0; i < scans.size(); ++i) {
        if (i > 0) path += (scans[i].pose.translation() - scans[i - 1].pose.translation()).norm();
        if (i > 0 && path < options_.place_recognition_spacing) continue;
        described.push_back(i);
        described_scans.push_back(scans[i]);
        path = 0.0;
      }
      const auto matches = registration::recognizePlaces(
          described_scans, [&](std::size_t k) { return load(described[k]); }, options_.place_recognition_options,
          &recognition, &recognition_progress);
      recognized = matches.size();
      dropped = deskewed = 0;  // the figures count the proposal's loads, as without place recognition
      for (const auto& m : matches) {
        guessed.push_back({described[m.earlier], described[m.later], m.T_from_to_guess, kScanContext});
      }
    }
    registration::LoopProposalReport report;
    const auto candidates =
        registration::proposeLoopCandidates(scans, load, known, options_.candidates, &report, &proposal_progress, guessed);
    const auto verify_start = std::chrono::steady_clock::now();
    const std::vector<LoopDecision> decisions = decideLoops(snapshot, scans, candidates, options_);
    const double verify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - verify_start).count();

    std::vector<session::LoopClosure> loops = snapshot.loop_closures;
    session::LoopId next = snapshot.nextLoopId();
    double fitness_sum = 0.0;
    std::size_t accepted = 0, recognized_proposed = 0, recognized_accepted = 0;
    std::map<std::string, std::size_t> kept_proposed;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const auto& c = candidates[k];
      const LoopDecision& d = decisions[k];
      session::LoopClosure loop;
      loop.id = next++;
      loop.from = c.from;
      loop.to = c.to;
      loop.measurement = c.T_from_to;
      loop.information = 0.5 * (c.information + c.information.transpose());  // exactly symmetric for the file
      loop.verified = d.verified;
      loop.status = d.verified && options_.auto_accept ? session::LoopStatus::Accepted : session::LoopStatus::Proposed;
      loop.origin = session::LoopOrigin::Auto;
      loop.fitness = std::clamp(c.fitness, 0.0, 1.0);
      loop.inlier_rmse = c.inlier_rmse;
      loop.method = c.source == "radius" ? c.method : c.method + " (" + c.source + ")";
      loop.score = c.score;
      loop.reason = d.reason;
      const bool from_recognition = c.source == kScanContext;
      recognized_proposed += from_recognition ? 1 : 0;
      if (loop.status == session::LoopStatus::Accepted) {
        ++accepted;
        recognized_accepted += from_recognition ? 1 : 0;
      } else {
        ++kept_proposed[d.verified ? "auto_accept off" : d.kind];
      }
      loops.push_back(loop);
      fitness_sum += c.fitness;
    }

    StepResult out;
    if (!candidates.empty()) {
      session::SessionPatch patch;
      patch.loop_closures = std::move(loops);
      out.command = session::makePatchCommand("loops", std::move(patch));
    }
    char text[512];
    std::snprintf(text, sizeof text,
                  "%zu new loops: %zu accepted, %zu kept proposed (%zu pairs within %.1f m, %zu guessed; %zu already "
                  "known, %zu same revisit as a known loop, %zu not tried, %zu low overlap, %zu registrations failed, "
                  "%zu below the fitness gate, %zu same revisit, %zu over max_loops)",
                  candidates.size(), accepted, candidates.size() - accepted, report.pairs_in_radius, options_.candidates.search_radius,
                  report.guessed_pairs, report.already_known, report.near_known, report.suppressed, report.low_overlap,
                  report.registration_failed, report.below_gate, report.same_revisit, report.over_cap);
    out.summary.text = text;
    if (options_.place_recognition) {
      std::snprintf(text, sizeof text, "; place recognition: %zu matches in %zu scans, %zu became loops (%zu accepted)", recognized, recognition.scans,
                    recognized_proposed, recognized_accepted);
      out.summary.text += text;
    }
    if (!kept_proposed.empty()) {
      out.summary.text += "; kept proposed:";
      for (const auto& [why, n] : kept_proposed) out.summary.text += " " + std::to_string(n) + " " + why;
    }
    nlohmann::json reasons = nlohmann::json::object();
    for (const auto& [why, n] : kept_proposed) reasons[why] = n;
    out.summary.figures = {
        {"scans_with_pose", scans.size()},
        {"pairs_in_radius", report.pairs_in_radius},
        {"guessed_pairs", report.guessed_pairs},
        {"already_known", report.already_known},
        {"near_known", report.near_known},
        {"near_rejected", report.near_rejected},
        {"not_tried", report.suppressed},
        {"low_overlap", report.low_overlap},
        {"registered", report.registered},
        {"registration_failed", report.registration_failed},
        {"below_gate", report.below_gate},
        {"same_revisit", report.same_revisit},
        {"over_cap", report.over_cap},
        {"proposed", candidates.size()},
        {"accepted", accepted},
        {"kept_proposed", candidates.size() - accepted},
        {"kept_proposed_reasons", reasons},
        {"auto_accept", options_.auto_accept},
        {"place_recognition", options_.place_recognition},
        {"place_recognition_matches", recognized},
        {"place_recognition_loops", recognized_proposed},
        {"place_recognition_accepted", recognized_accepted},
        {"place_recognition_scans", recognition.scans},
        {"place_recognition_registrations", recognition.registrations},
        {"mean_fitness", candidates.empty() ? 0.0 : fitness_sum / static_cast<double>(candidates.size())},
        {"method", registration::registrationMethodName(options_.candidates.registration.method)},
        {"dropped_non_finite_points", dropped},
        {"scans_deskewed", deskewed},
    };
    out.summary.timings = {{"place recognition", recognition.loading_seconds + recognition.describe_seconds +
                                                     recognition.query_seconds},
                           {"read scans", report.loading_seconds},
                           {"submaps", report.submap_seconds},
                           {"registration", report.registration_seconds},
                           {"verification", verify_seconds}};
    return out;
  }

 private:
  LoopsStepOptions options_;
  GuessedPairSource guess_;
};

}  // namespace

std::unique_ptr<Step> makeLoopsStep(const nlohmann::json& options) {
  return std::make_unique<LoopsStep>(loopsOptionsFromJson(options), GuessedPairSource{});
}

std::unique_ptr<Step> makeLoopsStepWithGuesses(const LoopsStepOptions& options, GuessedPairSource guess) {
  if (const std::string problem = options.validate(); !problem.empty()) throw std::invalid_argument("loops options: " + problem);
  return std::make_unique<LoopsStep>(options, std::move(guess));
}

}  // namespace mapstation::pipeline
