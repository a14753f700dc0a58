#include "mapstation/io/posegraph_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/text_reader.hpp"
#include "text_format_support.hpp"

namespace mapstation::io {
namespace {

using Index = std::pair<int, int>;
// Where the six numbers of a 2D information record go in the 3x3 matrix (upper triangle).
constexpr std::array<Index, 6> kG2oInfo2{{{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};
// TORO lists inf_ff inf_fs inf_ss inf_rr inf_fr inf_sr: the rotation diagonal before the
// cross terms with rotation.
constexpr std::array<Index, 6> kToroInfo2{{{0, 0}, {0, 1}, {1, 1}, {2, 2}, {0, 2}, {1, 2}}};

constexpr const char* kSupported =
    "VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX, VERTEX2, EDGE2, EQUIV";

class PoseGraphParser {
 public:
  explicit PoseGraphParser(const std::filesystem::path& file) : reader_(file) {}

  PoseGraphFile parse() {
    std::string line;
    while (reader_.next(line)) {
      if (isBlankOrComment(line)) continue;
      const auto tokens = splitTokens(line);
      const std::string_view keyword = tokens[0];
      if (keyword == "VERTEX_SE2" || keyword == "VERTEX2") {
        parseVertex2(tokens);
      } else if (keyword == "EDGE_SE2") {
        parseEdge2(tokens, kG2oInfo2, "from to dx dy dtheta I11 I12 I13 I22 I23 I33");
      } else if (keyword == "EDGE2") {
        parseEdge2(tokens, kToroInfo2, "from to dx dy dtheta I11 I12 I22 I33 I13 I23");
      } else if (keyword == "VERTEX_SE3:QUAT") {
        parseVertex3(tokens);
      } else if (keyword == "EDGE_SE3:QUAT") {
        parseEdge3(tokens);
      } else if (keyword == "FIX") {
        parseFix(tokens);
      } else if (keyword == "EQUIV") {
        // TORO merges the two nodes; we keep the graph as is and report how many were skipped.
        requireFields(tokens, 2, "id1 id2");
        readId(tokens[1]);
        readId(tokens[2]);
        graph_.format = PoseGraphFormat::Toro;
        ++graph_.ignored_lines;
      } else if (keyword == "VERTEX3" || keyword == "EDGE3") {
        reader_.fail("TORO 3D records (" + std::string(keyword) +
                     ") are not supported; convert the graph to g2o VERTEX_SE3:QUAT/EDGE_SE3:QUAT");
      } else {
        reader_.fail("unknown keyword '" + std::string(keyword) + "' (supported: " + kSupported + ")");
      }
    }
    return std::move(graph_);
  }

 private:
  void requireFields(const std::vector<std::string_view>& tokens, std::size_t expected, const char* layout) const {
    if (tokens.size() - 1 != expected) {
      reader_.fail(std::string(tokens[0]) + " needs " + std::to_string(expected) + " values after the keyword (" +
                   layout + "), got " + std::to_string(tokens.size() - 1));
    }
  }

  void setDimension(int dimension, std::string_view keyword) {
    if (graph_.dimension == 0) {
      graph_.dimension = dimension;
      dimension_line_ = reader_.lineNumber();
    } else if (graph_.dimension != dimension) {
      reader_.fail(std::string(keyword) + " is a " + std::to_string(dimension) + "D record, but line " +
                   std::to_string(dimension_line_) + " made this a " + std::to_string(graph_.dimension) +
                   "D graph; mixing 2D and 3D records is not supported");
    }
  }

  long readId(std::string_view token) const { return static_cast<long>(reader_.toInt(token, "vertex id")); }

  void noteVertex(long id) {
    const auto [it, inserted] = vertex_lines_.try_emplace(id, reader_.lineNumber());
    if (!inserted) {
      reader_.fail("vertex id " + std::to_string(id) + " is defined twice (first at line " +
                   std::to_string(it->second) + ")");
    }
  }

  void markToro(std::string_view keyword) {
    if (keyword == "VERTEX2" || keyword == "EDGE2") graph_.format = PoseGraphFormat::Toro;
  }

  void parseVertex2(const std::vector<std::string_view>& tokens) {
    requireFields(tokens, 4, "id x y theta");
    setDimension(2, tokens[0]);
    markToro(tokens[0]);
    static const char* const kNames[3] = {"x", "y", "theta"};
    double v[3];
    const long id = readId(tokens[1]);
    detail::parseNumbers(reader_, tokens, 2, 3, kNames, v);
    noteVertex(id);
    graph_.vertices2.push_back({id, geometry::Pose2(v[0], v[1], geometry::normalizeAngle(v[2]))});
  }

  void parseEdge2(const std::vector<std::string_view>& tokens, const std::array<Index, 6>& order,
                  const char* layout) {
    requireFields(tokens, 11, layout);
    setDimension(2, tokens[0]);
    markToro(tokens[0]);
    static const char* const kNames[9] = {"dx", "dy", "dtheta", "information", "information",
                                          "information", "information", "information", "information"};
    double v[9];
    Edge2 edge;
    edge.from = readId(tokens[1]);
    edge.to = readId(tokens[2]);
    detail::parseNumbers(reader_, tokens, 3, 9, kNames, v);
    edge.measurement = geometry::Pose2(v[0], v[1], geometry::normalizeAngle(v[2]));
    edge.information.setZero();
    for (std::size_t k = 0; k < 6; ++k) {
      const auto [r, c] = order[k];
      edge.information(r, c) = edge.information(c, r) = v[3 + k];
    }
    graph_.edges2.push_back(edge);
  }

  // x y z qx qy qz qw starting at tokens[first].
  geometry::Pose3 parsePose3(const std::vector<std::string_view>& tokens, std::size_t first) const {
    static const char* const kNames[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
    double v[7];
    detail::parseNumbers(reader_, tokens, first, 7, kNames, v);
    const auto q = detail::normalizedQuaternionOrFail(reader_.path(), reader_.lineNumber(), v[3], v[4], v[5], v[6]);
    return geometry::poseFromQuaternion({v[0], v[1], v[2]}, q);
  }

  void parseVertex3(const std::vector<std::string_view>& tokens) {
    requireFields(tokens, 8, "id x y z qx qy qz qw");
    setDimension(3, tokens[0]);
    const long id = readId(tokens[1]);
    const geometry::Pose3 pose = parsePose3(tokens, 2);
    noteVertex(id);
    graph_.vertices3.push_back({id, pose});
  }

  void parseEdge3(const std::vector<std::string_view>& tokens) {
    requireFields(tokens, 30, "from to x y z qx qy qz qw, then 21 information entries");
    setDimension(3, tokens[0]);
    Edge3 edge;
    edge.from = readId(tokens[1]);
    edge.to = readId(tokens[2]);
    edge.measurement = parsePose3(tokens, 3);
    std::size_t k = 10;
    for (int r = 0; r < 6; ++r) {
      for (int c = r; c < 6; ++c) {
        edge.information(r, c) = edge.information(c, r) = reader_.toDouble(tokens[k++], "information");
      }
    }
    graph_.edges3.push_back(edge);
  }

  void parseFix(const std::vector<std::string_view>& tokens) {
    if (tokens.size() < 2) reader_.fail("FIX needs at least one vertex id");
    for (std::size_t i = 1; i < tokens.size(); ++i) graph_.fixed.push_back(readId(tokens[i]));
  }

  TextReader reader_;
  PoseGraphFile graph_;
  std::size_t dimension_line_ = 0;
  std::unordered_map<long, std::size_t> vertex_lines_;
};

void appendId(std::string& out, long id) {
  out += ' ';
  out += std::to_string(id);
}

void appendValue(std::string& out, double value) {
  out += ' ';
  detail::appendNumber(out, value);
}

// Information is symmetric by definition; writing the symmetric part keeps a slightly
// asymmetric matrix (from accumulated round-off) from losing its lower triangle silently.
template <typename Matrix>
double symmetricEntry(const Matrix& I, int r, int c) {
  return 0.5 * (I(r, c) + I(c, r));
}

void appendGraph2(std::string& out, const PoseGraphFile& graph, PoseGraphFormat format) {
  const bool toro = format == PoseGraphFormat::Toro;
  const auto& order = toro ? kToroInfo2 : kG2oInfo2;
  for (const auto& v : graph.vertices2) {
    out += toro ? "VERTEX2" : "VERTEX_SE2";
    appendId(out, v.id);
    appendValue(out, v.pose.x);
    appendValue(out, v.pose.y);
    appendValue(out, v.pose.theta);
    out += '\n';
  }
  if (!graph.fixed.empty()) {
    out += "FIX";
    for (const long id : graph.fixed) appendId(out, id);
    out += '\n';
  }
  for (const auto& e : graph.edges2) {
    out += toro ? "EDGE2" : "EDGE_SE2";
    appendId(out, e.from);
    appendId(out, e.to);
    appendValue(out, e.measurement.x);
    appendValue(out, e.measurement.y);
    appendValue(out, e.measurement.theta);
    for (const auto& [r, c] : order) appendValue(out, symmetricEntry(e.information, r, c));
    out += '\n';
  }
}

void appendPose3(std::string& out, const geometry::Pose3& pose) {
  const Eigen::Quaterniond q = geometry::quaternionFromRotation(pose.linear());
  for (int i = 0; i < 3; ++i) appendValue(out, pose.translation()[i]);
  appendValue(out, q.x());
  appendValue(out, q.y());
  appendValue(out, q.z());
  appendValue(out, q.w());
}

void appendGraph3(std::string& out, const PoseGraphFile& graph) {
  for (const auto& v : graph.vertices3) {
    out += "VERTEX_SE3:QUAT";
    appendId(out, v.id);
    appendPose3(out, v.pose);
    out += '\n';
  }
  if (!graph.fixed.empty()) {
    out += "FIX";
    for (const long id : graph.fixed) appendId(out, id);
    out += '\n';
  }
  for (const auto& e : graph.edges3) {
    out += "EDGE_SE3:QUAT";
    appendId(out, e.from);
    appendId(out, e.to);
    appendPose3(out, e.measurement);
    for (int r = 0; r < 6; ++r) {
      for (int c = r; c < 6; ++c) appendValue(out, symmetricEntry(e.information, r, c));
    }
    out += '\n';
  }
}

void checkFiniteGraph(const std::filesystem::path& file, const PoseGraphFile& graph) {
  auto refuse = [&](const std::string& what) { fail(file, what + " has a non-finite value; nothing was written"); };
  for (const auto& v : graph.vertices2) {
    if (!v.pose.isFinite()) refuse("vertex " + std::to_string(v.id));
  }
  for (const auto& e : graph.edges2) {
    if (!e.measurement.isFinite() || !e.information.allFinite()) {
      refuse("edge " + std::to_string(e.from) + "-" + std::to_string(e.to));
    }
  }
  for (const auto& v : graph.vertices3) detail::checkFinitePose(file, v.pose, "vertex " + std::to_string(v.id));
  for (const auto& e : graph.edges3) {
    const std::string which = "edge " + std::to_string(e.from) + "-" + std::to_string(e.to);
    detail::checkFinitePose(file, e.measurement, which);
    if (!e.information.allFinite()) refuse(which);
  }
}

}  // namespace

std::size_t PoseGraphFile::poseCount() const {
  std::vector<long> ids;
  if (dimension == 3) {
    ids.reserve(vertices3.size() + 2 * edges3.size());
    for (const auto& v : vertices3) ids.push_back(v.id);
    for (const auto& e : edges3) ids.insert(ids.end(), {e.from, e.to});
  } else {
    ids.reserve(vertices2.size() + 2 * edges2.size());
    for (const auto& v : vertices2) ids.push_back(v.id);
    for (const auto& e : edges2) ids.insert(ids.end(), {e.from, e.to});
  }
  std::sort(ids.begin(), ids.end());
  return static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
}

PoseGraphFile readPoseGraph(const std::filesystem::path& file) { return PoseGraphParser(file).parse(); }

void writePoseGraph(const std::filesystem::path& file, const PoseGraphFile& graph, PoseGraphFormat format) {
  const bool has2 = !graph.vertices2.empty() || !graph.edges2.empty();
  const bool has3 = !graph.vertices3.empty() || !graph.edges3.empty();
  if (has2 && has3) fail(file, "the graph holds both 2D and 3D records; nothing was written");
  checkFiniteGraph(file, graph);
  if (format == PoseGraphFormat::Toro) {
    if (has3) fail(file, "TORO output supports 2D graphs only; write 3D graphs as g2o");
    if (!graph.fixed.empty()) fail(file, "TORO has no FIX record; write the graph as g2o to keep its fixed vertices");
  }
  std::string out;
  out.reserve((graph.vertices2.size() + graph.vertices3.size()) * 120 +
              graph.edges2.size() * 250 + graph.edges3.size() * 700 + 64);
  if (has3) {
    appendGraph3(out, graph);
  } else {
    appendGraph2(out, graph, format);
  }
  writeFileAtomically(file, out);
}

}  // namespace mapstation::io
