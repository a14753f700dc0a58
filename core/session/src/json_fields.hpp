#pragma once
// Strict reading of JSON documents (session.json, HDMapping .mjs): parsing with a nesting limit
// and duplicate-key detection, and typed field access whose errors name the file and the JSON
// path of the bad value (e.g. "scans[3].odometry: expected 16 numbers"). Private to core/session.
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mapstation/geometry/se3.hpp"

namespace mapstation::session::detail {

using nlohmann::json;

// "a.b", "a[3]"; the root path is "".
std::string childPath(const std::string& path, const std::string& key);
std::string indexPath(const std::string& path, std::size_t index);

// Parses `text`. Before nlohmann builds anything, the nesting depth is checked (a hostile file
// must not exhaust the stack) and a SAX pass rejects duplicate keys, which nlohmann would
// otherwise resolve silently by keeping the last. Syntax errors name the byte offset.
json parseJsonText(const std::string& text, const std::filesystem::path& source, int max_depth);
// Reads the whole file (which must exist and be a regular file) and parses it.
json parseJsonFile(const std::filesystem::path& file, int max_depth);

// Typed access with errors at a JSON path of `source`.
class JsonFields {
 public:
  explicit JsonFields(std::filesystem::path source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;

  void expectObject(const json& value, const std::string& path) const;
  void expectArray(const json& value, const std::string& path) const;
  // Fails on a key of `object` that is not in `known`.
  void rejectUnknownKeys(const json& object, std::initializer_list<const char*> known,
                         const std::string& path) const;

  // The member `key` of `object` (an object), or a "missing key" error.
  const json& require(const json& object, const char* key, const std::string& path) const;
  // nullptr when absent.
  const json* find(const json& object, const char* key) const;

  double finiteNumber(const json& value, const std::string& path) const;
  // JSON null -> nullopt.
  std::optional<double> finiteNumberOrNull(const json& value, const std::string& path) const;
  std::int64_t integer(const json& value, const std::string& path) const;
  std::string string(const json& value, const std::string& path) const;
  bool boolean(const json& value, const std::string& path) const;

  // Optional members with a default when absent.
  double numberOr(const json& object, const char* key, double fallback, const std::string& path) const;
  std::string stringOr(const json& object, const char* key, const std::string& fallback,
                       const std::string& path) const;
  bool booleanOr(const json& object, const char* key, bool fallback, const std::string& path) const;

  // 16 numbers, row-major 4x4 with last row 0 0 0 1 and an orthonormal rotation (within 1e-5,
  // re-orthonormalized when it is not exact to 1e-12, e.g. typed by hand with few digits).
  geometry::Pose3 pose(const json& value, const std::string& path) const;
  // 21 (upper triangle, row by row) or 36 (full, row-major) numbers; symmetric, positive
  // semi-definite.
  geometry::Matrix6d information(const json& value, const std::string& path) const;

  const std::filesystem::path& source() const { return source_; }

 private:
  std::filesystem::path source_;
};

// Writers matching JsonFields::pose / information.
json poseToJson(const geometry::Pose3& pose);
json informationToJson(const geometry::Matrix6d& information);

}  // namespace mapstation::session::detail
