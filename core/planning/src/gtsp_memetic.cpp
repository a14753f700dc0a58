#include "mapstation/planning/gtsp_memetic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace mapstation::planning {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Individual {
  std::vector<int> order;  // clusters
  std::vector<int> nodes;  // node per position
  double cost = kInf;
};

class Solver {
 public:
  Solver(const GtspInstance& in, const GtspOptions& opt) : in_(in), opt_(opt), rng_(opt.seed) {
    n_ = static_cast<int>(in.clusters.size());
    // Neighbour lists by representative position.
    const int k = std::min(opt.neighbours, n_ - 1);
    near_.resize(n_);
    for (int c = 0; c < n_; ++c) {
      std::vector<int> others;
      for (int o = 0; o < n_; ++o) if (o != c) others.push_back(o);
      const auto dist = [&](int o) { return (in.cluster_position[o] - in.cluster_position[c]).squaredNorm(); };
      std::partial_sort(others.begin(), others.begin() + k, others.end(),
                        [&](int a, int b) { return dist(a) < dist(b) || (dist(a) == dist(b) && a < b); });
      near_[c].assign(others.begin(), others.begin() + k);
    }
    for (const auto& cluster : in.clusters)
      for (int x : cluster) nodes_ = std::max(nodes_, static_cast<std::size_t>(x) + 1);
    // Floats are plenty for transfer times (seconds, 7 digits) and halve the table: 2^24 entries
    // (64 MB) memoise every edge of an instance of 4000 nodes.
    constexpr std::size_t kMaxMemo = std::size_t{1} << 24;
    if ((nodes_ + 1) * nodes_ <= kMaxMemo) memo_.assign((nodes_ + 1) * nodes_, std::numeric_limits<float>::quiet_NaN());
  }

  // The search asks for the same few edges over and over (local search, node DP): they are
  // memoised in a dense table (row 0: from the start) when it stays small, else computed each time.
  double edge(int from_node, int to_node) const {
    if (memo_.empty()) return computeEdge(from_node, to_node);
    float& m = memo_[static_cast<std::size_t>(from_node + 1) * nodes_ + static_cast<std::size_t>(to_node)];
    if (std::isnan(m)) m = static_cast<float>(computeEdge(from_node, to_node));
    return m;
  }
  double computeEdge(int from_node, int to_node) const {
    return (from_node < 0 ? in_.start_transfer(to_node) : in_.transfer(from_node, to_node)) + in_.node_cost(to_node);
  }

  double exactCost(const std::vector<int>& nodes) const {
    double c = 0.0;
    for (std::size_t p = 0; p < nodes.size(); ++p) c += computeEdge(p == 0 ? -1 : nodes[p - 1], nodes[p]);
    return c;
  }

  // Cluster optimisation: the best node of each cluster for this order (exact, by DP).
  // The DP's tables are flat, position p's entries from start_[p] on, in buffers that serve every
  // call (the search makes thousands).
  void optimiseNodes(Individual& ind) const {
    const int n = static_cast<int>(ind.order.size());
    start_.resize(n + 1);
    start_[0] = 0;
    for (int p = 0; p < n; ++p) start_[p + 1] = start_[p] + in_.clusters[ind.order[p]].size();
    best_.assign(start_[n], kInf);
    from_.assign(start_[n], -1);
    for (int p = 0; p < n; ++p) {
      const auto& nodes = in_.clusters[ind.order[p]];
      double* best = best_.data() + start_[p];
      int* from = from_.data() + start_[p];
      for (std::size_t j = 0; j < nodes.size(); ++j) {
        if (p == 0) { best[j] = edge(-1, nodes[j]); continue; }
        const auto& prev = in_.clusters[ind.order[p - 1]];
        const double* prev_best = best_.data() + start_[p - 1];
        for (std::size_t i = 0; i < prev.size(); ++i) {
          const double c = prev_best[i] + edge(prev[i], nodes[j]);
          if (c < best[j]) best[j] = c, from[j] = static_cast<int>(i);
        }
      }
    }
    ind.nodes.assign(n, -1);
    const double* last = best_.data() + start_[n - 1];
    int j = static_cast<int>(std::min_element(last, last + (start_[n] - start_[n - 1])) - last);
    ind.cost = last[j];
    for (int p = n - 1; p >= 0; --p) {
      ind.nodes[p] = in_.clusters[ind.order[p]][j];
      j = from_[start_[p] + j];
    }
  }

  double cost(const Individual& ind) const {
    double c = 0.0;
    for (std::size_t p = 0; p < ind.nodes.size(); ++p) c += edge(p == 0 ? -1 : ind.nodes[p - 1], ind.nodes[p]);
    return c;
  }

  // Relocation local search: move one cluster (with its best node for the new neighbours) next to
  // one of its spatial neighbours, first improvement, until no move improves; then re-optimise nodes.
  void localSearch(Individual& ind) const {
    for (int round = 0; round < 8; ++round) {
      bool improved = false;
      std::vector<int> pos(n_);
      const auto reindex = [&] { for (int p = 0; p < n_; ++p) pos[ind.order[p]] = p; };
      reindex();
      for (int c = 0; c < n_; ++c) {
        const int p = pos[c];
        const int prev = p > 0 ? ind.nodes[p - 1] : -1;
        const bool has_next = p + 1 < n_;
        const int node = ind.nodes[p];
        // Gain of taking c out.
        double removal = edge(prev, node) + (has_next ? edge(node, ind.nodes[p + 1]) : 0.0) -
                         (has_next ? edge(prev, ind.nodes[p + 1]) : 0.0);
        double best_delta = -1e-9;
        int best_q = -1, best_node = -1;
        // Candidate gaps: just before or after a neighbour (positions in the order without c).
        for (int o : near_[c]) {
          for (int side = 0; side < 2; ++side) {
            int q = pos[o] + side;  // insert before position q (in the original indexing)
            if (q == p || q == p + 1) continue;
            const int a = q - 1 >= 0 ? ind.nodes[q - 1] : -1;
            const bool b_exists = q < n_;
            const int b = b_exists ? ind.nodes[q] : -1;
            const double old_link = b_exists ? edge(a, b) : 0.0;
            for (int x : in_.clusters[c]) {
              const double add = edge(a, x) + (b_exists ? edge(x, b) : 0.0) - old_link;
              const double delta = add - removal;
              if (delta < best_delta) best_delta = delta, best_q = q, best_node = x;
            }
          }
        }
        if (best_q < 0) continue;
        ind.order.erase(ind.order.begin() + p);
        ind.nodes.erase(ind.nodes.begin() + p);
        const int q = best_q > p ? best_q - 1 : best_q;
        ind.order.insert(ind.order.begin() + q, c);
        ind.nodes.insert(ind.nodes.begin() + q, best_node);
        reindex();
        improved = true;
      }
      const double before = cost(ind);
      optimiseNodes(ind);
      if (!improved && ind.cost >= before - 1e-9) break;
    }
    ind.cost = cost(ind);
  }

  Individual randomGreedy() {
    Individual ind;
    std::vector<char> used(n_, 0);
    int cur = -1, cur_cluster = -1;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::pair<double, int>> cand;
    for (int step = 0; step < n_; ++step) {
      // The three cheapest next clusters; pick the best with probability 0.6, else one of the others.
      // Only the spatial neighbours of the current cluster are asked while any of them is left
      // (scanning every cluster at every step was most of a large map's planning time); the
      // whole set otherwise.
      cand.clear();
      const auto consider = [&](int c) {
        double b = kInf;
        for (int x : in_.clusters[c]) b = std::min(b, edge(cur, x));
        cand.push_back({b, c});
      };
      if (cur_cluster >= 0) {
        for (int c : near_[cur_cluster]) if (!used[c]) consider(c);
      }
      if (cand.empty()) {
        for (int c = 0; c < n_; ++c) if (!used[c]) consider(c);
      }
      const std::size_t k = std::min<std::size_t>(3, cand.size());
      std::partial_sort(cand.begin(), cand.begin() + k, cand.end());
      std::size_t pick = 0;
      if (k > 1 && u(rng_) > 0.6) pick = 1 + static_cast<std::size_t>(u(rng_) * (k - 1)) % (k - 1);
      const int c = cand[pick].second;
      used[c] = 1;
      int best = in_.clusters[c][0];
      for (int x : in_.clusters[c]) if (edge(cur, x) < edge(cur, best)) best = x;
      ind.order.push_back(c);
      cur = best;
      cur_cluster = c;
    }
    optimiseNodes(ind);
    return ind;
  }

  // Ordered crossover (OX) on the cluster sequence: a slice of parent a, the rest in b's order.
  Individual crossover(const Individual& a, const Individual& b) {
    std::uniform_int_distribution<int> d(0, n_ - 1);
    int i = d(rng_), j = d(rng_);
    if (i > j) std::swap(i, j);
    std::vector<char> taken(n_, 0);
    Individual child;
    for (int p = i; p <= j; ++p) taken[a.order[p]] = 1;
    std::vector<int> rest;
    for (int c : b.order) if (!taken[c]) rest.push_back(c);
    child.order.insert(child.order.end(), rest.begin(), rest.begin() + std::min<int>(i, rest.size()));
    for (int p = i; p <= j; ++p) child.order.push_back(a.order[p]);
    child.order.insert(child.order.end(), rest.begin() + std::min<int>(i, rest.size()), rest.end());
    return child;
  }

  void mutate(Individual& ind) {
    // Move a random segment to a random place.
    std::uniform_int_distribution<int> d(0, n_ - 1);
    int i = d(rng_), j = d(rng_);
    if (i > j) std::swap(i, j);
    std::vector<int> seg(ind.order.begin() + i, ind.order.begin() + j + 1);
    ind.order.erase(ind.order.begin() + i, ind.order.begin() + j + 1);
    std::uniform_int_distribution<int> q(0, static_cast<int>(ind.order.size()));
    const int at = q(rng_);
    ind.order.insert(ind.order.begin() + at, seg.begin(), seg.end());
  }

  GtspResult run() {
    const auto t0 = Clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    GtspResult out;
    const int pop_size = opt_.population > 0 ? opt_.population : std::clamp(n_ / 4, 8, 24);
    std::vector<Individual> pop;
    if (static_cast<int>(opt_.warm_start.size()) == n_) {
      Individual warm;
      warm.order = opt_.warm_start;
      optimiseNodes(warm);
      localSearch(warm);
      pop.push_back(std::move(warm));
    }
    const auto over_limit = [&] { return opt_.time_limit_s > 0.0 && elapsed() > opt_.time_limit_s; };
    bool limited = false;
    for (int i = static_cast<int>(pop.size()); i < pop_size; ++i) {
      if (i > 0 && opt_.time_limit_s > 0.0 && elapsed() > 0.3 * opt_.time_limit_s) { limited = true; break; }
      Individual ind = randomGreedy();
      localSearch(ind);
      pop.push_back(std::move(ind));
    }
    const auto best_of = [&] {
      return std::min_element(pop.begin(), pop.end(), [](const Individual& a, const Individual& b) { return a.cost < b.cost; });
    };
    const Individual initial = *best_of();
    out.initial_cost = exactCost(initial.nodes);
    double best = out.initial_cost;
    int stall = 0;
    out.termination = limited ? "time limit" : "generation budget";
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(pop.size()) - 1);
    for (out.generations = 0; out.generations < opt_.max_generations; ++out.generations) {
      if (over_limit()) { out.termination = "time limit"; break; }
      if (stall >= opt_.stall_generations) { out.termination = "stalled"; out.converged = true; break; }
      const auto tournament = [&]() -> const Individual& {
        const Individual& a = pop[pick(rng_)];
        const Individual& b = pop[pick(rng_)];
        return a.cost <= b.cost ? a : b;
      };
      Individual child = crossover(tournament(), tournament());
      if (u(rng_) < 0.3) mutate(child);
      optimiseNodes(child);
      localSearch(child);
      auto worst = std::max_element(pop.begin(), pop.end(), [](const Individual& a, const Individual& b) { return a.cost < b.cost; });
      const bool duplicate = std::any_of(pop.begin(), pop.end(), [&](const Individual& i) { return std::abs(i.cost - child.cost) < 1e-9; });
      if (!duplicate && child.cost < worst->cost) *worst = std::move(child);
      const double now = best_of()->cost;
      if (now < best - 1e-9) best = now, stall = 0; else ++stall;
    }
    // The search compares memoised (float) edges; the cost reported is the exact one, and a tour
    // that only won on the floats' rounding does not replace the initial best.
    const Individual& b = *best_of();
    const double exact = exactCost(b.nodes);
    const Individual& chosen = exact <= out.initial_cost ? b : initial;
    out.order = chosen.order;
    out.nodes = chosen.nodes;
    out.cost = std::min(exact, out.initial_cost);
    out.seconds = elapsed();
    return out;
  }

 private:
  const GtspInstance& in_;
  const GtspOptions& opt_;
  std::mt19937_64 rng_;
  int n_ = 0;
  std::vector<std::vector<int>> near_;
  std::size_t nodes_ = 0;
  mutable std::vector<float> memo_;
  mutable std::vector<std::size_t> start_;  // optimiseNodes' buffers
  mutable std::vector<double> best_;
  mutable std::vector<int> from_;
};

}  // namespace

std::string GtspOptions::validate() const {
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) return "time_limit must be >= 0 (seconds, 0: none)";
  if (population < 0) return "population must be 0 (automatic) or positive";
  if (max_generations < 0 || stall_generations < 1) return "max_generations must be >= 0 and stall_generations >= 1";
  if (neighbours < 1) return "neighbours must be at least 1";
  return {};
}

double tourCost(const GtspInstance& in, const std::vector<int>& nodes) {
  double c = 0.0;
  for (std::size_t p = 0; p < nodes.size(); ++p) {
    c += (p == 0 ? in.start_transfer(nodes[p]) : in.transfer(nodes[p - 1], nodes[p])) + in.node_cost(nodes[p]);
  }
  return c;
}

GtspResult solveGtspMemetic(const GtspInstance& instance, const GtspOptions& options) {
  if (instance.clusters.empty()) return GtspResult{{}, {}, 0.0, 0.0, 0, true, "trivial", 0.0};
  if (instance.clusters.size() == 1) {
    GtspResult r;
    double best = kInf;
    for (int x : instance.clusters[0]) {
      const double c = instance.start_transfer(x) + instance.node_cost(x);
      if (c < best) best = c, r.nodes = {x};
    }
    r.order = {0};
    r.cost = r.initial_cost = best;
    r.converged = true;
    r.termination = "trivial";
    return r;
  }
  Solver solver(instance, options);
  return solver.run();
}

GtspResult solveGtspGreedy(const GtspInstance& in) {
  const auto t0 = Clock::now();
  GtspResult r;
  const int n = static_cast<int>(in.clusters.size());
  std::vector<char> used(n, 0);
  int cur = -1;
  for (int step = 0; step < n; ++step) {
    double best_t = kInf, best_c = kInf;
    int best_node = -1, best_cluster = -1;
    for (int c = 0; c < n; ++c) {
      if (used[c]) continue;
      for (int x : in.clusters[c]) {
        const double t = cur < 0 ? in.start_transfer(x) : in.transfer(cur, x);
        const double total = t + in.node_cost(x);
        if (t < best_t - 1e-9 || (t < best_t + 1e-9 && total < best_c)) best_t = t, best_c = total, best_node = x, best_cluster = c;
      }
    }
    used[best_cluster] = 1;
    r.order.push_back(best_cluster);
    r.nodes.push_back(best_node);
    cur = best_node;
  }
  r.cost = r.initial_cost = tourCost(in, r.nodes);
  r.converged = true;
  r.termination = "greedy";
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace mapstation::planning
