#pragma once
// An open equality-generalized TSP: visit exactly one node of every cluster, starting from a fixed
// start, minimising start_transfer(first) + Σ transfer(a, b) + Σ node_cost(node). Solved by a
// memetic algorithm in the spirit of Gutin & Karapetyan (2010): a population of cluster orders,
// ordered crossover that keeps whole clusters, cluster optimisation (the best node per cluster for
// a fixed order, by dynamic programming) and a local search of cluster relocations. The random
// numbers come from the seed only and the search stops on a generation budget (or when it stalls),
// so the result is the same on any machine. The optional wall-clock limit may only shorten the
// search; a run stopped by it says so in `termination`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mapstation::planning {

struct GtspInstance {
  std::vector<std::vector<int>> clusters;       // node ids per cluster (every node in one cluster)
  std::function<double(int, int)> transfer;     // node a's end to node b's start
  std::function<double(int)> start_transfer;    // the start to node b's start
  std::function<double(int)> node_cost;         // the time spent in node b itself
  std::vector<Eigen::Vector2d> cluster_position;  // a representative point per cluster (neighbour lists)
};

struct GtspOptions {
  std::uint64_t seed = 1;
  double time_limit_s = 0.0;   // wall-clock cap, 0: none (a limit makes the result machine-dependent)
  int population = 0;           // 0: from the instance size (8..24)
  int max_generations = 400;    // the deterministic budget
  int stall_generations = 60;   // stop after this many generations without a better best tour
  int neighbours = 10;          // insertion positions tried near each cluster in the local search
  std::vector<int> warm_start;  // optional cluster order put into the initial population
  std::string validate() const;
};

struct GtspResult {
  std::vector<int> order;   // cluster per position
  std::vector<int> nodes;   // chosen node per position
  double cost = 0.0;
  double initial_cost = 0.0;  // best of the initial population
  int generations = 0;
  bool converged = false;     // stopped by stall_generations
  std::string termination;    // "stalled", "generation budget", "time limit", "trivial", "greedy"
  double seconds = 0.0;
};

double tourCost(const GtspInstance& instance, const std::vector<int>& nodes);

GtspResult solveGtspMemetic(const GtspInstance& instance, const GtspOptions& options);

// The nearest-neighbour baseline: repeatedly the node of an unvisited cluster with the cheapest
// transfer from where the robot is (ties broken by node cost).
GtspResult solveGtspGreedy(const GtspInstance& instance);

}  // namespace mapstation::planning
