#pragma once
// Internal: strict reading of the simulator's JSON files (worlds, scenarios). Every problem is
// an IoError naming the file and the JSON location ("primitives[3].size: ..."); keys that are
// not understood are errors too, so a typo in an asset never goes unnoticed.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace mapstation::simulation::detail {

// Parses a whole file; a syntax error names its byte offset.
nlohmann::json parseJsonFile(const std::filesystem::path& file);

class JsonObject {
 public:
  // Fails unless `value` is an object.
  JsonObject(const nlohmann::json& value, std::string where, std::filesystem::path file);

  bool has(const std::string& key) const;
  const nlohmann::json& raw(const std::string& key);  // required

  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  // Finite numbers only.
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  double positive(const std::string& key);
  double positive(const std::string& key, double fallback);
  double nonNegative(const std::string& key, double fallback);
  std::int64_t integer(const std::string& key, std::int64_t min, std::int64_t max);
  Eigen::Vector3d vector3(const std::string& key);
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback);
  Eigen::Vector2d vector2(const std::string& key);
  // An array (possibly empty); each element is read by the caller through element().
  const nlohmann::json& array(const std::string& key);
  JsonObject object(const std::string& key);

  // Location text for a child element: "<where>.<key>[<index>]".
  std::string childWhere(const std::string& key, std::size_t index) const;
  const std::string& where() const { return where_; }
  const std::filesystem::path& file() const { return file_; }

  // Fails naming the first key that no accessor asked for.
  void rejectUnknownKeys() const;
  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void failKey(const std::string& key, const std::string& problem) const;

 private:
  const nlohmann::json& value_;
  std::string where_;
  std::filesystem::path file_;
  mutable std::set<std::string> used_;
};

// Reads an array of n finite numbers; `where` names it in errors.
Eigen::VectorXd numberArray(const nlohmann::json& value, std::size_t n, const std::string& where,
                            const std::filesystem::path& file);

}  // namespace mapstation::simulation::detail
