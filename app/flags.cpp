#include "flags.hpp"

#include <algorithm>
#include <sstream>

namespace mapstation::app {
namespace {

// "0.25", "1", "1e-06": the shortest text that reads back the same.
std::string numberText(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

bool isPositional(const std::string& arg) { return arg.empty() || arg[0] != '-' || arg == "-"; }

}  // namespace

bool Flags::within(double value, const FlagBounds& b) { return b.contains(value); }

std::string Flags::describe(FlagKind kind, const FlagBounds& b) {
  const bool integer = kind == FlagKind::Int;
  const std::string what = integer ? "an integer" : "a number";
  if (b.min && *b.min == 0.0 && b.min_exclusive && !b.max) return integer ? "a positive integer" : "a positive number";
  if (b.min && b.max && !b.min_exclusive) return what + " from " + numberText(*b.min) + " to " + numberText(*b.max);
  std::string text = what;
  if (b.min) text += (b.min_exclusive ? " > " : " >= ") + numberText(*b.min);
  if (b.max) text += std::string(b.min ? " and" : "") + " <= " + numberText(*b.max);
  return text;
}

Flags::Flag& Flags::add(std::string name, FlagKind kind, std::string value_name, std::string help) {
  Flag f;
  f.names.push_back(std::move(name));
  f.kind = kind;
  f.value_name = std::move(value_name);
  f.help = std::move(help);
  flags_.push_back(std::move(f));
  return flags_.back();
}

Flags::Flag& Flags::toggle(std::string name, std::string help, std::function<void()> on) {
  Flag& f = add(std::move(name), FlagKind::Bool, {}, std::move(help));
  f.set = [on = std::move(on)](const std::string&, const std::string&) {
    on();
    return std::string();
  };
  return f;
}

Flags::Flag& Flags::toggle(std::string name, std::string help, bool* target) {
  return toggle(std::move(name), std::move(help), [target] { *target = true; });
}

Flags::Flag& Flags::number(std::string name, std::string value_name, std::string help,
                           std::function<void(double)> sink, FlagBounds bounds, std::string expected) {
  Flag& f = add(std::move(name), FlagKind::Double, std::move(value_name), std::move(help));
  if (expected.empty()) expected = describe(FlagKind::Double, bounds);
  f.set = [sink = std::move(sink), bounds, expected](const std::string& flag, const std::string& value) {
    const auto n = parseNumber(value);
    if (!n || !within(*n, bounds)) return flag + " needs " + expected + ", got '" + value + "'";
    sink(*n);
    return std::string();
  };
  return f;
}

Flags::Flag& Flags::number(std::string name, std::string value_name, std::string help, double* target,
                           FlagBounds bounds, std::string expected) {
  return number(std::move(name), std::move(value_name), std::move(help), [target](double v) { *target = v; }, bounds,
                std::move(expected));
}

Flags::Flag& Flags::option(const options::OptionSpec& spec, std::function<void(const nlohmann::json&)> sink) {
  using options::Kind;
  const char* value_name = "X";
  FlagKind kind = FlagKind::String;
  switch (spec.kind) {
    case Kind::Bool: value_name = "true|false"; break;
    case Kind::Integer: value_name = "N"; kind = FlagKind::Int; break;
    case Kind::Number: kind = FlagKind::Double; break;
    case Kind::Text: value_name = "TEXT"; break;
    case Kind::Choice: value_name = "NAME"; break;
    case Kind::NumberList: value_name = "X,X,..."; break;
    case Kind::Point2: value_name = "x,y"; break;
  }
  Flag& f = add(spec.flag(), kind, value_name, spec.helpText());
  for (const std::string& alias : spec.aliases) f.names.push_back(options::OptionSpec::flagName(alias));
  f.set = [spec, sink = std::move(sink)](const std::string& flag, const std::string& value) {
    nlohmann::json parsed;
    if (std::string problem = spec.parse(value, &parsed); !problem.empty()) return flag + " " + problem;
    sink(parsed);
    return std::string();
  };
  return f;
}

Flags::Flag& Flags::option(const options::OptionSpec& spec, nlohmann::json* settings) {
  const std::string name = spec.name;
  return option(spec, [settings, name](const nlohmann::json& v) {
    nlohmann::json* at = settings;
    std::string rest = name;
    for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
      at = &(*at)[rest.substr(0, dot)];
    }
    (*at)[rest] = v;
  });
}

Flags::Flag& Flags::custom(std::string name, FlagKind kind, std::string value_name, std::string help, Setter set) {
  Flag& f = add(std::move(name), kind, std::move(value_name), std::move(help));
  f.set = [set = std::move(set)](const std::string&, const std::string& value) { return set(value); };
  return f;
}

void Flags::positional(std::string name, std::string* target) {
  take_positional_ = [name = std::move(name), target](const std::string& value) -> std::string {
    if (!target->empty()) return "more than one " + name + " given ('" + *target + "', '" + value + "')";
    *target = value;
    return {};
  };
}

const Flags::Flag* Flags::find(const std::string& name) const {
  for (const Flag& f : flags_) {
    if (std::find(f.names.begin(), f.names.end(), name) != f.names.end()) return &f;
  }
  return nullptr;
}

std::string Flags::parse(const std::vector<std::string>& args) const {
  std::vector<const Flag*> seen;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (isPositional(arg)) {
      if (!take_positional_) return "unknown argument '" + arg + "'";
      if (std::string problem = take_positional_(arg); !problem.empty()) return problem;
      continue;
    }
    std::string name = arg;
    std::optional<std::string> value;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
    }
    const Flag* flag = find(name);
    if (!flag) return "unknown option '" + arg + "'";
    const std::string& shown = name;  // as the user spelled it (an alias stays an alias)
    if (flag->once && std::find(seen.begin(), seen.end(), flag) != seen.end()) return shown + " is given twice";
    seen.push_back(flag);
    if (flag->kind == FlagKind::Bool) {
      if (value) return shown + " takes no value, got '" + *value + "'";
      if (std::string problem = flag->set(shown, {}); !problem.empty()) return problem;
      continue;
    }
    if (!value && flag->optional_value) {
      const bool next_is_value = i + 1 < args.size() && !args[i + 1].empty() && args[i + 1][0] != '-';
      value = next_is_value ? args[++i] : std::string();
      if (std::string problem = flag->set(shown, *value); !problem.empty()) return problem;
      continue;
    }
    if (!value) {
      if (i + 1 >= args.size()) return shown + " needs a value";
      value = args[++i];
    }
    if (value->empty() && !flag->allow_empty) return shown + " needs a value";
    if (std::string problem = flag->set(shown, *value); !problem.empty()) return problem;
  }
  return {};
}

std::string Flags::help() const {
  std::vector<std::string> heads;
  std::size_t width = 0;
  for (const Flag& f : flags_) {
    std::string head;
    for (const std::string& n : f.names) head += (head.empty() ? "" : ", ") + n;
    if (!f.value_name.empty()) head += f.optional_value ? " [" + f.value_name + "]" : " " + f.value_name;
    width = std::max(width, head.size());
    heads.push_back(head);
  }
  width = std::min<std::size_t>(width, 18);
  std::string out;
  for (std::size_t k = 0; k < flags_.size(); ++k) {
    const std::string indent(2 + width + 2, ' ');
    std::string line = "  " + heads[k];
    // A head longer than the column puts its help on the next line.
    if (heads[k].size() > width) {
      line += "\n" + indent;
    } else {
      line += std::string(width + 2 - heads[k].size(), ' ');
    }
    std::string help = flags_[k].help;
    for (std::size_t pos = 0; (pos = help.find('\n', pos)) != std::string::npos; pos += 1 + indent.size()) {
      help.insert(pos + 1, indent);
    }
    out += (k ? "\n" : "") + line + help;
  }
  return out;
}

}  // namespace mapstation::app
