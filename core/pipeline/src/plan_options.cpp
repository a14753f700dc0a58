#include "mapstation/pipeline/plan_options.hpp"

#include <stdexcept>
#include <string>

namespace mapstation::pipeline {

const options::OptionTable<planning::CoveragePlanOptions>& planOptionTable() {
  using options::Kind;
  using options::option;
  using options::Range;
  using O = planning::CoveragePlanOptions;
  static const options::OptionTable<O> table = [] {
    options::OptionTable<O> t("plan", O{});
#define MS_AT(member) [](O& o) -> auto& { return o.member; }
    t.add(option("radius", "coverage (and robot) radius", "m", Range::positive()), MS_AT(radius));
    t.add(option("v_max", "top speed", "m/s", Range::positive()), MS_AT(limits.v_max)).alias("vmax");
    t.add(option("a_max", "acceleration and braking", "m/s²", Range::positive()), MS_AT(limits.a_max)).alias("amax");
    t.add(option("sharp_turn_deg", "turns above this are full stops", "deg", Range::between(0, 180)),
          MS_AT(limits.sharp_turn_deg));
    t.add(option("overlap", "fraction of the coverage diameter neighbouring lanes share", "", Range::between(0, 0.9)),
          MS_AT(overlap));
    options::OptionSpec start = option("start", "start position in the map frame (none: where the plan likes)", "m");
    start.kind = Kind::Point2;
    start.nullable = true;
    t.addCustom(
        start,
        [](const O& o) { return o.start ? nlohmann::json{o.start->x(), o.start->y()} : nlohmann::json(nullptr); },
        [](O& o, const nlohmann::json& v) {
          if (v.is_null()) o.start.reset();
          else o.start = Eigen::Vector2d(v[0].get<double>(), v[1].get<double>());
        });
    t.add(option("seed", "seed of the tour search (same seed, same plan)"), MS_AT(seed));
    t.add(option("generations", "generation budget of the tour search (deterministic: the same plan on any machine)",
                 "", Range::between(0, 1000000)),
          MS_AT(tour_generations));
    t.add(option("time_limit", "wall-clock cap of the whole plan; it can only cut the search short (0 = none)", "s",
                 Range::atLeast(0)),
          MS_AT(time_limit_s));
    // Sessions written before the generation budget hold "budget" (seconds of tour search, always
    // the old default of 10 s). Read as a wall-clock cap it would make their plans depend on the
    // machine again, so it is checked and otherwise ignored: "time_limit" is the cap set on purpose.
    t.ignore("budget", Kind::Number);
    options::OptionSpec planner = options::choice(
        "planner", "full, or a simpler variant for comparison", {"full", "one-direction", "global-greedy", "naive-lanes"});
    t.addCustom(
        planner, [](const O& o) { return nlohmann::json(planning::plannerVariantName(o.variant)); },
        [](O& o, const nlohmann::json& v) {
          for (auto variant : {planning::PlannerVariant::Full, planning::PlannerVariant::OneDirection,
                               planning::PlannerVariant::GlobalGreedy, planning::PlannerVariant::NaiveLanes}) {
            if (v.get<std::string>() == planning::plannerVariantName(variant)) o.variant = variant;
          }
        });
    t.add(option("min_cell_area",
                 "decomposition cells smaller than this many lane spacings squared merge into a neighbour "
                 "(larger: fewer cells, a much faster tour search)",
                 "", Range::atLeast(0)),
          MS_AT(min_cell_lane_areas))
        .alias("min_cell_lane_areas");
    t.add(option("rounded_turns", "join neighbouring lanes with rounded U-turns (false: stop-turn-go only)"),
          MS_AT(rounded_turns));
#undef MS_AT
    return t;
  }();
  return table;
}

planning::CoveragePlanOptions planOptionsFromJson(const nlohmann::json& options) {
  const planning::CoveragePlanOptions o = planOptionTable().read(options);
  if (const std::string problem = o.validate(); !problem.empty()) throw std::invalid_argument("plan options: " + problem);
  return o;
}

nlohmann::json planOptionsToJson(const planning::CoveragePlanOptions& options) {
  return planOptionTable().write(options);
}

}  // namespace mapstation::pipeline
