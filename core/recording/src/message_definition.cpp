// Parsing .msg text (ROS 1 and ROS 2 flavours) into field lists, with the built-ins filling in
// the types the stored text leaves out.
#include "message_definition.hpp"

#include <set>
#include <stdexcept>

#include "builtin_definitions.hpp"

namespace mapstation::recording::detail {
namespace {

constexpr int kMaxNesting = 32;  // deeper than any real message; stops crafted definitions

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool primitiveNamed(const std::string& name, Primitive& out) {
  static const std::map<std::string, Primitive> names = {
      {"bool", Primitive::Bool},       {"int8", Primitive::Int8},       {"uint8", Primitive::UInt8},
      {"byte", Primitive::UInt8},      {"char", Primitive::UInt8},      {"int16", Primitive::Int16},
      {"uint16", Primitive::UInt16},   {"int32", Primitive::Int32},     {"uint32", Primitive::UInt32},
      {"int64", Primitive::Int64},     {"uint64", Primitive::UInt64},   {"float32", Primitive::Float32},
      {"float64", Primitive::Float64}, {"string", Primitive::String},   {"wstring", Primitive::String},
  };
  const auto it = names.find(name);
  if (it == names.end()) return false;
  out = it->second;
  return true;
}

std::string packageOf(const std::string& type) {
  const auto slash = type.find('/');
  return slash == std::string::npos ? "" : type.substr(0, slash);
}

std::string shortName(const std::string& type) {
  const auto slash = type.rfind('/');
  return slash == std::string::npos ? type : type.substr(slash + 1);
}

}  // namespace

std::size_t primitiveSize(Primitive p) {
  switch (p) {
    case Primitive::Bool: case Primitive::Int8: case Primitive::UInt8: return 1;
    case Primitive::Int16: case Primitive::UInt16: return 2;
    case Primitive::Int32: case Primitive::UInt32: case Primitive::Float32: return 4;
    case Primitive::Int64: case Primitive::UInt64: case Primitive::Float64: return 8;
    case Primitive::String: case Primitive::None: return 0;
  }
  return 0;
}

int MessageSpec::indexOf(const std::string& field) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == field) return static_cast<int>(i);
  }
  return -1;
}

std::string normalizedTypeName(const std::string& type) {
  if (type == "Header") return "std_msgs/Header";
  const auto first = type.find('/');
  if (first != std::string::npos) {
    const auto second = type.find('/', first + 1);
    if (second != std::string::npos) return type.substr(0, first) + "/" + type.substr(second + 1);  // pkg/msg/T
  }
  return type;
}

MessageRegistry::MessageRegistry(const std::string& top_type, const std::string& definition_text, Flavor flavor)
    : flavor_(flavor) {
  const std::string top = normalizedTypeName(top_type);
  if (!trim(definition_text).empty()) {
    parseText(top, definition_text);
  } else if (const char* builtin = builtinDefinition(top, flavor)) {
    parseText(top, builtin);
  } else {
    throw std::invalid_argument("the bag stores no message definition for " + top_type +
                                " and MapStation has no built-in one");
  }
  top_ = &resolve(top, 0);
}

void MessageRegistry::parseText(const std::string& top_type, const std::string& text) {
  // Sections: the top type's body, then "===...", "MSG: pkg/Type", that type's body, ...
  struct Section {
    std::string type, body;
    std::size_t first_line;
  };
  std::vector<Section> sections{{top_type, "", 1}};
  std::size_t line_no = 0, pos = 0;
  bool expect_msg_line = false;
  while (pos < text.size()) {
    auto end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.size() >= 3 && line.compare(0, 3, "===") == 0 && line.find_first_not_of('=') == std::string::npos) {
      expect_msg_line = true;
      continue;
    }
    if (expect_msg_line) {
      if (line.empty()) continue;
      if (line.compare(0, 4, "MSG:") != 0) {
        throw std::invalid_argument("definition line " + std::to_string(line_no) +
                                    ": expected 'MSG: pkg/Type' after a '===' line, found '" + line + "'");
      }
      sections.push_back({normalizedTypeName(trim(line.substr(4))), "", line_no + 1});
      expect_msg_line = false;
      continue;
    }
    sections.back().body += line + "\n";
  }
  for (const Section& s : sections) {
    if (!specs_.count(s.type)) parseOne(s.type, s.body, s.first_line);  // the first definition wins
  }
}

MessageSpec& MessageRegistry::parseOne(const std::string& type, const std::string& body, std::size_t first_line) {
  auto spec = std::make_unique<MessageSpec>();
  spec->name = type;
  std::size_t pos = 0, line_no = first_line;
  for (; pos < body.size(); ++line_no) {
    auto end = body.find('\n', pos);
    if (end == std::string::npos) end = body.size();
    const std::string line = trim(body.substr(pos, end - pos));
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const auto type_end = line.find_first_of(" \t");
    if (type_end == std::string::npos) {
      throw std::invalid_argument(type + " definition line " + std::to_string(line_no) + ": '" + line +
                                  "' has a type but no field name");
    }
    std::string field_type = line.substr(0, type_end);
    std::string rest = trim(line.substr(type_end));
    // A constant is NAME=VALUE or NAME = VALUE (its value may hold '#'); a ROS 2 field may
    // follow its name with a default value, which may hold '='.
    const auto name_stop = rest.find_first_of(" \t=#");
    const auto after_name = name_stop == std::string::npos ? std::string::npos : rest.find_first_not_of(" \t", name_stop);
    if (after_name != std::string::npos && rest[after_name] == '=') continue;
    const auto hash = rest.find('#');
    if (hash != std::string::npos) rest = trim(rest.substr(0, hash));
    const auto name_end = rest.find_first_of(" \t");
    FieldSpec field;
    field.name = rest.substr(0, name_end);  // a ROS 2 default value may follow
    if (field.name.empty()) {
      throw std::invalid_argument(type + " definition line " + std::to_string(line_no) + ": no field name");
    }
    // Arrays: T[N], T[], T[<=N] (bounded, serialized as a sequence).
    const auto bracket = field_type.find('[');
    if (bracket != std::string::npos) {
      const auto close = field_type.find(']', bracket);
      if (close == std::string::npos || close + 1 != field_type.size()) {
        throw std::invalid_argument(type + " definition line " + std::to_string(line_no) + ": bad array type '" +
                                    field_type + "'");
      }
      const std::string inside = field_type.substr(bracket + 1, close - bracket - 1);
      if (inside.empty() || inside.compare(0, 2, "<=") == 0) {
        field.array = FieldSpec::Array::Variable;
      } else {
        if (inside.find_first_not_of("0123456789") != std::string::npos || inside.size() > 9) {
          throw std::invalid_argument(type + " definition line " + std::to_string(line_no) +
                                      ": bad array length in '" + field_type + "'");
        }
        field.array = FieldSpec::Array::Fixed;
        field.fixed_length = std::stoul(inside);
      }
      field_type = field_type.substr(0, bracket);
    }
    const auto bound = field_type.find("<=");  // string<=N
    if (bound != std::string::npos) field_type = field_type.substr(0, bound);
    if (!primitiveNamed(field_type, field.primitive)) {
      field.primitive = Primitive::None;
      if (field_type == "time" || field_type == "duration") {
        field.type_name = "builtin/" + field_type;  // ROS 1 builtins: two 32-bit fields
      } else if (field_type == "Header") {
        field.type_name = "std_msgs/Header";
      } else if (field_type.find('/') == std::string::npos) {
        field.type_name = packageOf(type) + "/" + field_type;
      } else {
        field.type_name = normalizedTypeName(field_type);
      }
    }
    spec->fields.push_back(std::move(field));
  }
  auto& slot = specs_[type];
  slot = std::move(spec);
  return *slot;
}

const MessageSpec& MessageRegistry::resolve(const std::string& type, int depth) {
  if (depth > kMaxNesting) throw std::invalid_argument("message types nest deeper than 32 levels at " + type);
  if (resolving_.count(type)) throw std::invalid_argument("message type " + type + " contains itself");
  auto it = specs_.find(type);
  if (it == specs_.end() || !it->second) {
    std::string text;
    if (type == "builtin/time") {
      text = "uint32 secs\nuint32 nsecs\n";
    } else if (type == "builtin/duration") {
      text = "int32 secs\nint32 nsecs\n";
    } else if (const char* builtin = builtinDefinition(type, flavor_)) {
      text = builtin;
    } else {
      // An unqualified name resolved in the wrong package: any stored type of that short name.
      for (auto& [name, spec] : specs_) {
        if (spec && shortName(name) == shortName(type)) return resolve(name, depth + 1);
      }
      throw std::invalid_argument("the definition uses type " + type + " but does not define it");
    }
    parseOne(type, text, 1);
    it = specs_.find(type);
  }
  MessageSpec& spec = *it->second;
  resolving_.insert(type);
  for (FieldSpec& f : spec.fields) {
    if (f.primitive == Primitive::None && !f.type) f.type = &resolve(f.type_name, depth + 1);
  }
  resolving_.erase(type);
  return spec;
}

}  // namespace mapstation::recording::detail
