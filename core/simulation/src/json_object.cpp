#include "json_object.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "mapstation/io/error.hpp"

namespace mapstation::simulation::detail {

nlohmann::json parseJsonFile(const std::filesystem::path& file) {
  // Asset files are a few hundred KB at most; anything far larger is not one of ours.
  constexpr std::uint64_t kMaxBytes = 64ull << 20;
  const std::uint64_t size = io::fileSizeOrFail(file);
  if (size > kMaxBytes) io::fail(file, "file is " + std::to_string(size) + " bytes, more than the 64 MiB a world or scenario may have");
  std::ifstream in(file, std::ios::binary);
  if (!in) io::fail(file, "cannot open for reading");
  std::ostringstream content;
  content << in.rdbuf();
  try {
    return nlohmann::json::parse(content.str());
  } catch (const nlohmann::json::parse_error& e) {
    io::failAtByte(file, e.byte, std::string("invalid JSON: ") + e.what());
  }
}

JsonObject::JsonObject(const nlohmann::json& value, std::string where, std::filesystem::path file)
    : value_(value), where_(std::move(where)), file_(std::move(file)) {
  if (!value_.is_object()) fail("expected a JSON object");
}

void JsonObject::fail(const std::string& problem) const {
  io::fail(file_, (where_.empty() ? std::string() : where_ + ": ") + problem);
}

void JsonObject::failKey(const std::string& key, const std::string& problem) const {
  io::fail(file_, (where_.empty() ? key : where_ + "." + key) + ": " + problem);
}

bool JsonObject::has(const std::string& key) const {
  used_.insert(key);
  return value_.contains(key);
}

const nlohmann::json& JsonObject::raw(const std::string& key) {
  used_.insert(key);
  const auto it = value_.find(key);
  if (it == value_.end()) failKey(key, "missing");
  return *it;
}

std::string JsonObject::string(const std::string& key) {
  const auto& v = raw(key);
  if (!v.is_string()) failKey(key, "expected a string");
  return v.get<std::string>();
}

std::string JsonObject::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

double JsonObject::number(const std::string& key) {
  const auto& v = raw(key);
  if (!v.is_number()) failKey(key, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) failKey(key, "non-finite value");
  return x;
}

double JsonObject::number(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

double JsonObject::positive(const std::string& key) {
  const double x = number(key);
  if (!(x > 0.0)) failKey(key, "must be positive, got " + std::to_string(x));
  return x;
}

double JsonObject::positive(const std::string& key, double fallback) { return has(key) ? positive(key) : fallback; }

double JsonObject::nonNegative(const std::string& key, double fallback) {
  if (!has(key)) return fallback;
  const double x = number(key);
  if (x < 0.0) failKey(key, "must not be negative, got " + std::to_string(x));
  return x;
}

std::int64_t JsonObject::integer(const std::string& key, std::int64_t min, std::int64_t max) {
  const auto& v = raw(key);
  if (!v.is_number_integer()) failKey(key, "expected an integer");
  const auto x = v.get<std::int64_t>();
  if (x < min || x > max) {
    failKey(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + std::to_string(x));
  }
  return x;
}

Eigen::Vector3d JsonObject::vector3(const std::string& key) {
  return numberArray(raw(key), 3, where_.empty() ? key : where_ + "." + key, file_);
}

Eigen::Vector3d JsonObject::vector3(const std::string& key, const Eigen::Vector3d& fallback) {
  return has(key) ? vector3(key) : fallback;
}

Eigen::Vector2d JsonObject::vector2(const std::string& key) {
  return numberArray(raw(key), 2, where_.empty() ? key : where_ + "." + key, file_);
}

const nlohmann::json& JsonObject::array(const std::string& key) {
  const auto& v = raw(key);
  if (!v.is_array()) failKey(key, "expected an array");
  return v;
}

JsonObject JsonObject::object(const std::string& key) {
  return JsonObject(raw(key), where_.empty() ? key : where_ + "." + key, file_);
}

std::string JsonObject::childWhere(const std::string& key, std::size_t index) const {
  return (where_.empty() ? key : where_ + "." + key) + "[" + std::to_string(index) + "]";
}

void JsonObject::rejectUnknownKeys() const {
  for (const auto& item : value_.items()) {
    if (!used_.count(item.key())) failKey(item.key(), "unknown key");
  }
}

Eigen::VectorXd numberArray(const nlohmann::json& value, std::size_t n, const std::string& where,
                            const std::filesystem::path& file) {
  if (!value.is_array() || value.size() != n) {
    io::fail(file, where + ": expected an array of " + std::to_string(n) + " numbers");
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!value[i].is_number()) io::fail(file, where + ": element " + std::to_string(i) + " is not a number");
    out[static_cast<Eigen::Index>(i)] = value[i].get<double>();
    if (!std::isfinite(out[static_cast<Eigen::Index>(i)])) io::fail(file, where + ": non-finite value");
  }
  return out;
}

}  // namespace mapstation::simulation::detail
