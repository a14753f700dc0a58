#pragma once
// A message definition as ROS stores it: the .msg text of the top-level type, then each type it
// depends on after a "=====" line and "MSG: pkg/Type" (ROS 1 connection headers, MCAP ros2msg
// schemas). Parsed into field lists; constants are read past, comments dropped.
#include <cstddef>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace mapstation::recording::detail {

enum class Primitive {
  Bool, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64, String,
  None  // the field is a message type
};
std::size_t primitiveSize(Primitive p);  // 0 for String / None

struct MessageSpec;

struct FieldSpec {
  std::string name;
  Primitive primitive = Primitive::None;
  std::string type_name;              // the resolved "pkg/Type" when primitive == None
  const MessageSpec* type = nullptr;  // set by MessageRegistry::resolve
  enum class Array { None, Fixed, Variable } array = Array::None;
  std::size_t fixed_length = 0;       // Array::Fixed
};

struct MessageSpec {
  std::string name;  // "pkg/Type" (ROS 2 "pkg/msg/Type" is stored without "msg/")
  std::vector<FieldSpec> fields;
  // Index of the field called `field`, or -1.
  int indexOf(const std::string& field) const;
};

enum class Flavor { Ros1, Ros2 };  // the builtins: ROS 1 time/duration and Header, or ROS 2

// "sensor_msgs/msg/PointCloud2" -> "sensor_msgs/PointCloud2"; "Header" -> "std_msgs/Header".
std::string normalizedTypeName(const std::string& type);

// The types of one topic: its definition text, then the built-in definitions for any type the
// text does not define. Throws std::invalid_argument with a message naming the line on bad text
// or an unknown type (callers wrap it in an io::IoError naming the bag).
class MessageRegistry {
 public:
  MessageRegistry(const std::string& top_type, const std::string& definition_text, Flavor flavor);
  const MessageSpec& top() const { return *top_; }
  Flavor flavor() const { return flavor_; }

 private:
  void parseText(const std::string& top_type, const std::string& text);
  MessageSpec& parseOne(const std::string& type, const std::string& body, std::size_t first_line);
  const MessageSpec& resolve(const std::string& type, int depth);

  Flavor flavor_;
  std::map<std::string, std::unique_ptr<MessageSpec>> specs_;
  std::set<std::string> resolving_;  // types being resolved, to refuse a type containing itself
  const MessageSpec* top_ = nullptr;
};

}  // namespace mapstation::recording::detail
