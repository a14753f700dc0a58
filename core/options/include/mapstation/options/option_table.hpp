#pragma once
// Options declared once. An OptionTable lists the user-settable fields of one Options struct:
// name, description, unit, default, bounds or allowed values, type (an OptionSpec each) and how to
// get and set the field. Everything else is derived from it: reading the step's JSON settings
// (defaults filled, type and range errors naming the option, old names accepted as aliases),
// writing them back under the current names, the range check of validate(), the CLI flags, the
// GUI's parameter widgets and the help text. Header-only, so every layer (core, app, gui) can use
// it; it depends on nlohmann json alone.
//
// Names: a field's name is its JSON key; a dotted name ("lio.max_iterations") is a key of a nested
// object. The CLI flag is the name with '_' and '.' as '-' ("--time-limit").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace mapstation::options {

enum class Kind {
  Bool,
  Integer,     // a whole number (JSON integer)
  Number,      // a finite real
  Text,        // any string
  Choice,      // one of OptionSpec::choices
  NumberList,  // a non-empty array of finite reals
  Point2,      // [x, y], or null when OptionSpec::nullable
};

// Bounds of a numeric option (of every entry for a NumberList). Both ends inclusive unless
// marked exclusive.
struct Range {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;

  static Range atLeast(double lo) {
    Range r;
    r.min = lo;
    return r;
  }
  static Range positive() {
    Range r = atLeast(0.0);
    r.min_exclusive = true;
    return r;
  }
  static Range between(double lo, double hi) {
    Range r = atLeast(lo);
    r.max = hi;
    return r;
  }
  bool bounded() const { return min.has_value() || max.has_value(); }
  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (min && (min_exclusive ? !(v > *min) : !(v >= *min))) return false;
    if (max && (max_exclusive ? !(v < *max) : !(v <= *max))) return false;
    return true;
  }
  // The nearest value inside (an exclusive end is approached by a tiny step).
  double clamp(double v) const {
    if (!std::isfinite(v)) v = min ? *min : (max ? *max : 0.0);
    if (min && v <= *min) v = min_exclusive ? std::nextafter(*min, INFINITY) : *min;
    if (max && v >= *max) v = max_exclusive ? std::nextafter(*max, -INFINITY) : *max;
    return v;
  }
  // "positive", ">= 0", "<= 5", "in [1, 6]"; empty when unbounded.
  std::string text() const {
    auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%g", v);
      return std::string(b);
    };
    if (min && max) {
      return std::string("in ") + (min_exclusive ? "(" : "[") + num(*min) + ", " + num(*max) + (max_exclusive ? ")" : "]");
    }
    if (min && *min == 0.0 && min_exclusive) return "positive";
    if (min) return (min_exclusive ? "> " : ">= ") + num(*min);
    if (max) return (max_exclusive ? "< " : "<= ") + num(*max);
    return {};
  }
};

// What help, the CLI and the GUI need to know of one option (no access to the struct).
struct OptionSpec {
  std::string name;
  std::string description;
  std::string unit;  // "m", "s", "deg", ...; empty for none
  Kind kind = Kind::Number;
  Range range;
  std::vector<std::string> choices;  // Kind::Choice
  std::vector<std::string> aliases;  // older names, still read (never written)
  bool nullable = false;             // null is a value ("none", e.g. the start of a plan)
  // Read and checked, never written, listed nowhere (a key old sessions hold that no longer
  // means anything).
  bool ignored = false;
  nlohmann::json default_value;  // filled in by the table

  // "--time-limit"
  std::string flag() const { return flagName(name); }
  static std::string flagName(std::string name) {
    std::replace(name.begin(), name.end(), '_', '-');
    std::replace(name.begin(), name.end(), '.', '-');
    return "--" + name;
  }

  OptionSpec& alias(std::string old_name) {
    aliases.push_back(std::move(old_name));
    return *this;
  }
  OptionSpec& allowNull() {
    nullable = true;
    return *this;
  }

  // "" when `v` has the right type and lies within the bounds, else "must be ..." (the problem).
  std::string check(const nlohmann::json& v) const {
    if (nullable && v.is_null()) return {};
    switch (kind) {
      case Kind::Bool:
        return v.is_boolean() ? "" : "must be true or false";
      case Kind::Text:
        return v.is_string() ? "" : "must be a string";
      case Kind::Choice: {
        if (v.is_string() && std::find(choices.begin(), choices.end(), v.get<std::string>()) != choices.end()) return {};
        return "must be " + choiceList("or") + (v.is_string() ? ", not '" + v.get<std::string>() + "'" : "");
      }
      case Kind::Integer:
        if (!v.is_number_integer()) return "must be an integer";
        return inRange(v.get<double>(), v.dump());
      case Kind::Number:
        if (!v.is_number()) return "must be a number";
        return inRange(v.get<double>(), v.dump());
      case Kind::NumberList:
        if (!v.is_array() || v.empty()) return "must be a non-empty array of numbers";
        for (const auto& x : v) {
          if (!x.is_number()) return "must be a non-empty array of numbers";
          if (std::string p = inRange(x.get<double>(), x.dump()); !p.empty()) return "entries " + p;
        }
        return {};
      case Kind::Point2:
        if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
            !std::isfinite(v[0].get<double>()) || !std::isfinite(v[1].get<double>())) {
          return "must be [x, y]" + std::string(unit.empty() ? "" : " in " + unit);
        }
        return {};
    }
    return {};
  }

  // "a, b or c"
  std::string choiceList(const char* last_word) const {
    std::string out;
    for (std::size_t i = 0; i < choices.size(); ++i) {
      out += (i == 0 ? "" : i + 1 == choices.size() ? std::string(" ") + last_word + " " : ", ") + choices[i];
    }
    return out;
  }

  // The value as a user types it: 0.25, true, icp, 1,2 (lists and points comma-separated), none.
  static std::string valueText(const nlohmann::json& v) {
    if (v.is_null()) return "none";
    if (v.is_string()) return v.get<std::string>();
    if (v.is_array()) {
      std::string out;
      for (const auto& x : v) out += (out.empty() ? "" : ",") + valueText(x);
      return out;
    }
    if (v.is_number_float()) {
      char b[32];
      std::snprintf(b, sizeof b, "%g", v.get<double>());
      return b;
    }
    return v.dump();
  }

  // One help line: "description (unit; positive), default 0.25"; choices are listed.
  std::string helpText() const {
    std::string extra = unit;
    const std::string bounds = kind == Kind::Choice ? choiceList("or") : range.text();
    if (!bounds.empty()) extra += (extra.empty() ? "" : "; ") + bounds;
    std::string out = description;
    if (!extra.empty()) out += " (" + extra + ")";
    return out + ", default " + valueText(default_value);
  }

  // Parses what a user typed (a CLI flag, a GUI text field) into the JSON value, type checked
  // and bounded; returns the problem ("must be ...") or "" and sets *out.
  std::string parse(const std::string& text, nlohmann::json* out) const {
    auto number = [](const std::string& t, double* v) {
      if (t.empty()) return false;
      char* end = nullptr;
      *v = std::strtod(t.c_str(), &end);
      return end == t.c_str() + t.size() && std::isfinite(*v);
    };
    auto split = [](const std::string& t) {
      std::vector<std::string> parts;
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = t.find(',', start);
        parts.push_back(t.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) return parts;
        start = comma + 1;
      }
    };
    nlohmann::json v;
    if (nullable && (text == "none" || text.empty())) {
      v = nullptr;
    } else {
      switch (kind) {
        case Kind::Bool:
          if (text != "true" && text != "false") return "must be true or false";
          v = text == "true";
          break;
        case Kind::Text:
        case Kind::Choice:
          v = text;
          break;
        case Kind::Integer: {
          long long n = 0;
          std::size_t used = 0;
          try {
            n = std::stoll(text, &used);
          } catch (const std::exception&) {
            used = 0;
          }
          if (text.empty() || used != text.size()) return check(nlohmann::json("x"));
          v = n;
          break;
        }
        case Kind::Number: {
          double d = 0;
          if (!number(text, &d)) return "must be a number";
          v = d;
          break;
        }
        case Kind::NumberList:
        case Kind::Point2: {
          v = nlohmann::json::array();
          for (const std::string& part : split(text)) {
            double d = 0;
            if (!number(part, &d)) return kind == Kind::Point2 ? check(nlohmann::json("x")) : "must be numbers separated by commas";
            v.push_back(d);
          }
          break;
        }
      }
    }
    if (std::string problem = check(v); !problem.empty()) return problem;
    *out = std::move(v);
    return {};
  }

 private:
  std::string inRange(double v, const std::string& shown) const {
    if (range.contains(v)) return {};
    return "must be " + range.text() + ", got " + shown;
  }
};

// Short constructors for the tables.
inline OptionSpec option(std::string name, std::string description, std::string unit = {}, Range range = {}) {
  OptionSpec s;
  s.name = std::move(name);
  s.description = std::move(description);
  s.unit = std::move(unit);
  s.range = range;
  return s;
}
inline OptionSpec choice(std::string name, std::string description, std::vector<std::string> choices) {
  OptionSpec s = option(std::move(name), std::move(description));
  s.kind = Kind::Choice;
  s.choices = std::move(choices);
  return s;
}

// The field table of one Options struct. `owner` names it in messages ("plan option radius ...").
template <class Options>
class OptionTable {
 public:
  struct Field {
    OptionSpec spec;
    std::function<nlohmann::json(const Options&)> get;
    std::function<void(Options&, const nlohmann::json&)> set;  // gets a checked value
  };

  OptionTable(std::string owner, Options defaults) : owner_(std::move(owner)), defaults_(std::move(defaults)) {}

  // A field reached by `access` (a function Options& -> T&); the kind follows from T unless the
  // spec's choices make it a Choice. T: bool, an integer, a floating type, std::string,
  // std::vector<double>.
  template <class Access>
  OptionSpec& add(OptionSpec spec, Access access) {
    using T = std::remove_reference_t<decltype(access(std::declval<Options&>()))>;
    if constexpr (std::is_same_v<T, bool>) {
      spec.kind = Kind::Bool;
    } else if constexpr (std::is_integral_v<T>) {
      spec.kind = Kind::Integer;
      if constexpr (std::is_unsigned_v<T>) {
        if (!spec.range.min) spec.range.min = 0.0;
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      spec.kind = Kind::Number;
    } else if constexpr (std::is_same_v<T, std::string>) {
      spec.kind = spec.choices.empty() ? Kind::Text : Kind::Choice;
    } else {
      static_assert(std::is_same_v<T, std::vector<double>>, "unsupported option type");
      spec.kind = Kind::NumberList;
    }
    return addCustom(
        std::move(spec), [access](const Options& o) { return nlohmann::json(access(const_cast<Options&>(o))); },
        [access](Options& o, const nlohmann::json& v) { access(o) = v.get<T>(); });
  }

  // An enum field written by name: spec.choices lists the names, nameOf(value) gives one and
  // fromName(name) a std::optional of the value.
  template <class Access, class NameOf, class FromName>
  OptionSpec& addNamed(OptionSpec spec, Access access, NameOf nameOf, FromName fromName) {
    spec.kind = Kind::Choice;
    return addCustom(
        std::move(spec),
        [access, nameOf](const Options& o) { return nlohmann::json(std::string(nameOf(access(const_cast<Options&>(o))))); },
        [access, fromName](Options& o, const nlohmann::json& v) {
          if (const auto value = fromName(v.get<std::string>())) access(o) = *value;
        });
  }

  // A field with its own conversion (enums by name, points, ...); spec.kind must be set.
  OptionSpec& addCustom(OptionSpec spec, std::function<nlohmann::json(const Options&)> get,
                        std::function<void(Options&, const nlohmann::json&)> set) {
    for (const Field& f : fields_) {
      if (f.spec.name == spec.name) throw std::logic_error(owner_ + " option " + spec.name + " is declared twice");
    }
    spec.default_value = get(defaults_);
    fields_.push_back({std::move(spec), std::move(get), std::move(set)});
    return fields_.back().spec;
  }

  // A key older sessions hold that no longer means anything: checked as `kind`, otherwise ignored.
  void ignore(std::string name, Kind kind) {
    OptionSpec spec;
    spec.name = std::move(name);
    spec.kind = kind;
    spec.ignored = true;
    fields_.push_back({std::move(spec), nullptr, nullptr});
  }

  const std::string& owner() const { return owner_; }
  const Options& defaults() const { return defaults_; }
  const std::vector<Field>& fields() const { return fields_; }
  // Every listed option (not the ignored ones), in table order.
  std::vector<OptionSpec> specs() const {
    std::vector<OptionSpec> out;
    for (const Field& f : fields_) {
      if (!f.spec.ignored) out.push_back(f.spec);
    }
    return out;
  }
  const Field* find(const std::string& name) const {
    for (const Field& f : fields_) {
      if (f.spec.name == name) return &f;
    }
    for (const Field& f : fields_) {
      if (std::find(f.spec.aliases.begin(), f.spec.aliases.end(), name) != f.spec.aliases.end()) return &f;
    }
    return nullptr;
  }

  // The options from a JSON object (null: the defaults): every key a field (or alias) of the
  // table, type and range checked. Throws std::invalid_argument naming the key.
  Options read(const nlohmann::json& json) const {
    Options o = defaults_;
    readInto(json, o);
    return o;
  }
  // The same over `o` as the base. `only`, when given, picks the fields applied (the others are
  // still checked): for a base that depends on some fields (a preset).
  void readInto(const nlohmann::json& json, Options& o, const std::function<bool(const OptionSpec&)>& only = {}) const {
    if (json.is_null()) return;
    if (!json.is_object()) throw std::invalid_argument(owner_ + " options must be a JSON object");
    std::vector<Found> found;
    collect(json, "", found);
    // Aliases first, so the current name wins when a file holds both.
    for (const bool alias : {true, false}) {
      for (const Found& f : found) {
        if (f.alias != alias || f.field->spec.ignored || (only && !only(f.field->spec))) continue;
        f.field->set(o, *f.value);
      }
    }
  }

  // Every field by its current name, nested objects for dotted names.
  nlohmann::json write(const Options& o) const {
    nlohmann::json json = nlohmann::json::object();
    for (const Field& f : fields_) {
      if (f.spec.ignored) continue;
      nlohmann::json* at = &json;
      std::string name = f.spec.name;
      for (std::size_t dot; (dot = name.find('.')) != std::string::npos; name = name.substr(dot + 1)) {
        at = &(*at)[name.substr(0, dot)];
      }
      (*at)[name] = f.get(o);
    }
    return json;
  }

  // The range check of validate(): "" when every field's value is fine, else "NAME must be ...".
  std::string check(const Options& o) const {
    for (const Field& f : fields_) {
      if (f.spec.ignored) continue;
      if (std::string problem = f.spec.check(f.get(o)); !problem.empty()) return f.spec.name + " " + problem;
    }
    return {};
  }

  // "  name  help text" for every option, one a line.
  std::string help() const {
    std::size_t width = 0;
    for (const Field& f : fields_) width = std::max(width, f.spec.name.size());
    std::string out;
    for (const Field& f : fields_) {
      if (f.spec.ignored) continue;
      out += "  " + f.spec.name + std::string(width + 2 - f.spec.name.size(), ' ') + f.spec.helpText() + "\n";
    }
    return out;
  }

 private:
  struct Found {
    const Field* field;
    const nlohmann::json* value;
    bool alias;
  };
  void collect(const nlohmann::json& json, const std::string& prefix, std::vector<Found>& found) const {
    for (auto it = json.begin(); it != json.end(); ++it) {
      const std::string key = prefix + it.key();
      const Field* field = find(key);
      if (!field) {
        const bool nested = std::any_of(fields_.begin(), fields_.end(), [&](const Field& f) {
          return f.spec.name.compare(0, key.size() + 1, key + ".") == 0;
        });
        if (!nested) throw std::invalid_argument("unknown " + owner_ + " option '" + key + "'");
        if (!it.value().is_object()) throw std::invalid_argument(owner_ + " option " + key + " must be an object");
        collect(it.value(), key + ".", found);
        continue;
      }
      if (std::string problem = field->spec.check(it.value()); !problem.empty()) {
        throw std::invalid_argument(owner_ + " option " + key + " " + problem);
      }
      found.push_back({field, &it.value(), field->spec.name != key});
    }
  }

  std::string owner_;
  Options defaults_;
  std::vector<Field> fields_;
};

}  // namespace mapstation::options
