#include "json_fields.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include "mapstation/geometry/rotation.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::session::detail {
namespace {

// nlohmann's messages start with "[json.exception.parse_error.101] "; the id helps nobody.
std::string withoutExceptionId(const std::string& message) {
  if (!message.empty() && message.front() == '[') {
    const auto close = message.find("] ");
    if (close != std::string::npos) return message.substr(close + 2);
  }
  return message;
}

// Counts brackets outside strings; fails at the byte where the depth first exceeds the limit.
void checkNestingDepth(const std::string& text, const std::filesystem::path& source, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        io::failAtByte(source, i, "JSON nested deeper than " + std::to_string(max_depth) + " levels");
      }
    } else if (c == ']' || c == '}') {
      --depth;  // unbalanced brackets are the parser's to report
    }
  }
}

// A SAX pass that only looks for duplicate object keys (and syntax errors, with their offset).
class DuplicateKeyFinder {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(number_integer_t) { return value(); }
  bool number_unsigned(number_unsigned_t) { return value(); }
  bool number_float(number_float_t, const string_t&) { return value(); }
  bool string(string_t&) { return value(); }
  bool binary(binary_t&) { return value(); }
  bool start_object(std::size_t) {
    frames_.push_back(Frame{true, valuePath(), {}, {}, 0});
    return true;
  }
  bool key(string_t& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) {
      duplicate_path_ = f.path;
      duplicate_key_ = k;
      return false;
    }
    f.current_key = k;
    return true;
  }
  bool end_object() {
    frames_.pop_back();
    return value();
  }
  bool start_array(std::size_t) {
    frames_.push_back(Frame{false, valuePath(), {}, {}, 0});
    return true;
  }
  bool end_array() {
    frames_.pop_back();
    return value();
  }
  bool parse_error(std::size_t position, const std::string&, const ::nlohmann::detail::exception& ex) {
    error_position_ = position;
    error_message_ = withoutExceptionId(ex.what());
    return false;
  }

  std::optional<std::string> duplicate_path_, duplicate_key_;
  std::optional<std::size_t> error_position_;
  std::string error_message_;

 private:
  struct Frame {
    bool is_object;
    std::string path;
    std::set<std::string> keys;
    std::string current_key;
    std::size_t next_index;
  };

  std::string valuePath() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.is_object ? childPath(f.path, f.current_key) : indexPath(f.path, f.next_index);
  }
  // Called after every complete value, so array indices advance.
  bool value() {
    if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().next_index;
    return true;
  }

  std::vector<Frame> frames_;
};

const char* typeName(const json& value) { return value.type_name(); }

}  // namespace

std::string childPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string indexPath(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

json parseJsonText(const std::string& text, const std::filesystem::path& source, int max_depth) {
  checkNestingDepth(text, source, max_depth);
  DuplicateKeyFinder finder;
  const bool ok = json::sax_parse(text, &finder);
  if (finder.error_position_) {
    // nlohmann counts the position from 1 (the character it stopped at); offsets are from 0.
    const std::size_t offset = *finder.error_position_ > 0 ? *finder.error_position_ - 1 : 0;
    io::failAtByte(source, offset, "not valid JSON: " + finder.error_message_);
  }
  if (finder.duplicate_key_) {
    throw io::IoError(source, finder.duplicate_path_->empty() ? "top level" : *finder.duplicate_path_,
                      "duplicate key '" + *finder.duplicate_key_ + "'");
  }
  if (!ok) io::fail(source, "not valid JSON");
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {  // not expected after the SAX pass, but never crash
    io::failAtByte(source, e.byte > 0 ? e.byte - 1 : 0, "not valid JSON: " + withoutExceptionId(e.what()));
  }
}

json parseJsonFile(const std::filesystem::path& file, int max_depth) {
  io::fileSizeOrFail(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) io::fail(file, "cannot open for reading");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) io::fail(file, "read failed");
  return parseJsonText(text, file, max_depth);
}

void JsonFields::fail(const std::string& path, const std::string& problem) const {
  throw io::IoError(source_, path.empty() ? "top level" : path, problem);
}

void JsonFields::expectObject(const json& value, const std::string& path) const {
  if (!value.is_object()) fail(path, std::string("expected an object, got ") + typeName(value));
}

void JsonFields::expectArray(const json& value, const std::string& path) const {
  if (!value.is_array()) fail(path, std::string("expected an array, got ") + typeName(value));
}

void JsonFields::rejectUnknownKeys(const json& object, std::initializer_list<const char*> known,
                                   const std::string& path) const {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool found = false;
    for (const char* k : known) found = found || it.key() == k;
    if (!found) fail(childPath(path, it.key()), "unknown key");
  }
}

const json& JsonFields::require(const json& object, const char* key, const std::string& path) const {
  const auto it = object.find(key);
  if (it == object.end()) fail(path, std::string("missing key '") + key + "'");
  return *it;
}

const json* JsonFields::find(const json& object, const char* key) const {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

double JsonFields::finiteNumber(const json& value, const std::string& path) const {
  if (!value.is_number()) fail(path, std::string("expected a number, got ") + typeName(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) fail(path, "non-finite number");
  return v;
}

std::optional<double> JsonFields::finiteNumberOrNull(const json& value, const std::string& path) const {
  if (value.is_null()) return std::nullopt;
  if (!value.is_number()) fail(path, std::string("expected a number or null, got ") + typeName(value));
  return finiteNumber(value, path);
}

std::int64_t JsonFields::integer(const json& value, const std::string& path) const {
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT64_MAX)) fail(path, "integer out of range");
    return static_cast<std::int64_t>(u);
  }
  if (!value.is_number_integer()) fail(path, std::string("expected an integer, got ") + typeName(value));
  return value.get<std::int64_t>();
}

std::string JsonFields::string(const json& value, const std::string& path) const {
  if (!value.is_string()) fail(path, std::string("expected a string, got ") + typeName(value));
  return value.get<std::string>();
}

bool JsonFields::boolean(const json& value, const std::string& path) const {
  if (!value.is_boolean()) fail(path, std::string("expected true or false, got ") + typeName(value));
  return value.get<bool>();
}

double JsonFields::numberOr(const json& object, const char* key, double fallback, const std::string& path) const {
  const json* v = find(object, key);
  return v ? finiteNumber(*v, childPath(path, key)) : fallback;
}

std::string JsonFields::stringOr(const json& object, const char* key, const std::string& fallback,
                                 const std::string& path) const {
  const json* v = find(object, key);
  return v ? string(*v, childPath(path, key)) : fallback;
}

bool JsonFields::booleanOr(const json& object, const char* key, bool fallback, const std::string& path) const {
  const json* v = find(object, key);
  return v ? boolean(*v, childPath(path, key)) : fallback;
}

namespace {

// Reads exactly `count` finite numbers (one of the allowed counts) from an array.
std::vector<double> readNumbers(const JsonFields& f, const json& value, const std::string& path,
                                std::initializer_list<std::size_t> counts, const std::string& expected) {
  bool size_ok = false;
  if (value.is_array()) {
    for (std::size_t c : counts) size_ok = size_ok || value.size() == c;
  }
  if (!size_ok) {
    f.fail(path, "expected " + expected + ", got " +
                     (value.is_array() ? "an array of " + std::to_string(value.size()) : std::string(value.type_name())));
  }
  std::vector<double> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    const json& e = value[i];
    if (!e.is_number()) f.fail(indexPath(path, i), std::string("expected a number, got ") + e.type_name());
    const double v = e.get<double>();
    if (!std::isfinite(v)) f.fail(indexPath(path, i), "non-finite number");
    out.push_back(v);
  }
  return out;
}

}  // namespace

geometry::Pose3 JsonFields::pose(const json& value, const std::string& path) const {
  const std::vector<double> v = readNumbers(*this, value, path, {16}, "16 numbers (a 4x4 matrix, row by row)");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0) {
    fail(path, "last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (R.determinant() < 0.0) fail(path, "rotation block is a reflection (determinant < 0)");
  if (!geometry::isRotation(R, 1e-5)) {
    const double err = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    std::ostringstream s;
    s << "rotation block is not orthonormal (max |R R^T - I| = " << err << ")";
    fail(path, s.str());
  }
  const Eigen::Matrix3d exact = geometry::isRotation(R, 1e-12) ? R : geometry::nearestRotation(R);
  return geometry::makePose(exact, m.topRightCorner<3, 1>());
}

geometry::Matrix6d JsonFields::information(const json& value, const std::string& path) const {
  const std::vector<double> v = readNumbers(*this, value, path, {21, 36},
                                            "21 numbers (upper triangle) or 36 (full 6x6)");
  geometry::Matrix6d m;
  if (v.size() == 21) {
    std::size_t k = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) m(r, c) = m(c, r) = v[k++];
  } else {
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) m(r, c) = v[static_cast<std::size_t>(6 * r + c)];
    const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) fail(path, "information matrix is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eig(m, Eigen::EigenvaluesOnly);
  const double smallest = eig.eigenvalues().minCoeff();
  const double scale = std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
  if (smallest < -1e-9 * scale) {
    std::ostringstream s;
    s << "information matrix is not positive semi-definite (smallest eigenvalue " << smallest << ")";
    fail(path, s.str());
  }
  return m;
}

json poseToJson(const geometry::Pose3& pose) {
  json a = json::array();
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.push_back(m(r, c));
  return a;
}

json informationToJson(const geometry::Matrix6d& information) {
  json a = json::array();
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) a.push_back(information(r, c));
  return a;
}

}  // namespace mapstation::session::detail
