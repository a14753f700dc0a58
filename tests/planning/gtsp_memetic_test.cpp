// The E-GTSP solver against brute force on small instances, and its determinism for a seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include "mapstation/planning/gtsp_memetic.hpp"

namespace mapstation::planning {
namespace {

// Clusters of two or three points each; a node's cost is its distance to the next node plus a
// per-node "sweep" cost; the start is the origin.
struct Points {
  std::vector<Eigen::Vector2d> at;
  std::vector<double> own;
  GtspInstance instance;
};

Points randomInstance(int clusters, std::uint64_t seed) {
  Points p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  int id = 0;
  for (int c = 0; c < clusters; ++c) {
    std::vector<int> nodes;
    const Eigen::Vector2d centre(u(rng), u(rng));
    const int m = 2 + c % 2;
    for (int k = 0; k < m; ++k) {
      p.at.push_back(centre + Eigen::Vector2d(u(rng), u(rng)) * 0.1);
      p.own.push_back(u(rng) * 0.2);
      nodes.push_back(id++);
    }
    p.instance.clusters.push_back(nodes);
    p.instance.cluster_position.push_back(centre);
  }
  return p;
}

void bind(Points& p) {
  p.instance.transfer = [&p](int a, int b) { return (p.at[a] - p.at[b]).norm(); };
  p.instance.start_transfer = [&p](int b) { return p.at[b].norm(); };
  p.instance.node_cost = [&p](int b) { return p.own[b]; };
}

double bruteForce(const GtspInstance& in) {
  const int n = static_cast<int>(in.clusters.size());
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    // Best node choice for this order by DP (exact).
    std::vector<double> cost;
    for (int x : in.clusters[perm[0]]) cost.push_back(in.start_transfer(x) + in.node_cost(x));
    for (int k = 1; k < n; ++k) {
      std::vector<double> next;
      for (int x : in.clusters[perm[k]]) {
        double b = std::numeric_limits<double>::infinity();
        const auto& prev = in.clusters[perm[k - 1]];
        for (std::size_t i = 0; i < prev.size(); ++i) b = std::min(b, cost[i] + in.transfer(prev[i], x));
        next.push_back(b + in.node_cost(x));
      }
      cost = next;
    }
    best = std::min(best, *std::min_element(cost.begin(), cost.end()));
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(GtspMemetic, FindsTheOptimumOfSmallInstances) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    Points p = randomInstance(7, seed);
    bind(p);
    const double optimum = bruteForce(p.instance);
    GtspOptions o;
    o.seed = seed;
    const GtspResult r = solveGtspMemetic(p.instance, o);
    EXPECT_NEAR(r.cost, optimum, 1e-9) << "instance " << seed;
    EXPECT_NEAR(tourCost(p.instance, r.nodes), r.cost, 1e-9);
    // One node of every cluster, each cluster once.
    std::vector<int> seen(p.instance.clusters.size(), 0);
    for (std::size_t k = 0; k < r.order.size(); ++k) {
      ++seen[r.order[k]];
      const auto& c = p.instance.clusters[r.order[k]];
      EXPECT_NE(std::find(c.begin(), c.end(), r.nodes[k]), c.end());
    }
    for (int s : seen) EXPECT_EQ(s, 1);
    EXPECT_LE(r.cost, r.initial_cost + 1e-12);
  }
}

TEST(GtspMemetic, SameSeedSameTour) {
  Points p = randomInstance(40, 9);
  bind(p);
  GtspOptions o;
  o.seed = 5;
  o.time_limit_s = 0.0;  // the generation budget stops it, not the clock
  const GtspResult a = solveGtspMemetic(p.instance, o);
  const GtspResult b = solveGtspMemetic(p.instance, o);
  EXPECT_NE(a.termination, "time limit");
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.cost, b.cost);
}

TEST(GtspMemetic, BeatsOrMatchesGreedy) {
  Points p = randomInstance(30, 11);
  bind(p);
  const GtspResult greedy = solveGtspGreedy(p.instance);
  const GtspResult memetic = solveGtspMemetic(p.instance, GtspOptions{});
  EXPECT_EQ(greedy.order.size(), 30u);
  EXPECT_LE(memetic.cost, greedy.cost + 1e-9);
}

TEST(GtspMemetic, TrivialInstances) {
  Points p = randomInstance(1, 3);
  bind(p);
  const GtspResult r = solveGtspMemetic(p.instance, GtspOptions{});
  ASSERT_EQ(r.nodes.size(), 1u);
  EXPECT_NEAR(r.cost, bruteForce(p.instance), 1e-12);
  GtspInstance empty;
  EXPECT_TRUE(solveGtspMemetic(empty, GtspOptions{}).nodes.empty());
  GtspOptions bad;
  bad.time_limit_s = -1.0;
  EXPECT_FALSE(bad.validate().empty());
}

}  // namespace
}  // namespace mapstation::planning
