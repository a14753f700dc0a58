#pragma once
// One flag parser for the subcommands. A command declares its flags (name, value name, help text,
// kind, bounds) and where each value goes, then parses its arguments with them:
//   --flag value  and  --flag=value   (a value may start with '-': `--start -1,2`)
//   -o value                          (short flags take no '=')
//   --toggle                          (bool flags take no value)
//   anything else not starting with '-' (or a lone "-") is a positional argument.
// parse() returns the first problem as one line naming the flag and the bad value (the command
// hands it to usageError), or an empty string. help() lists the flags for the command's usage.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mapstation/options/option_table.hpp"

namespace mapstation::app {

enum class FlagKind { Bool, Int, Double, String, Path };

// Bounds of a numeric flag: the option tables' range (min inclusive unless min_exclusive;
// "positive" is min 0, exclusive), so a flag declared by hand and one bound to a table check alike.
using FlagBounds = options::Range;

class Flags {
 public:
  // Takes a flag's value: returns the problem (a whole message) or an empty string.
  using Setter = std::function<std::string(const std::string& value)>;

  struct Flag {
    std::vector<std::string> names;  // the first is the one shown in messages
    FlagKind kind = FlagKind::String;
    std::string value_name;  // "N", "FILE", ...; empty for bool flags
    std::string help;        // may hold '\n' for more lines
    std::function<std::string(const std::string& flag, const std::string& value)> set;
    bool once = false;         // given twice is an error (else the last one wins)
    bool allow_empty = false;  // an empty value is taken (else "FLAG needs a value")
    // The value may be left out: then the next argument is taken only when it does not start
    // with '-' (or `--flag=value` is used), and without one `set` gets an empty value.
    bool optional_value = false;

    Flag& alias(std::string name) {
      names.push_back(std::move(name));
      return *this;
    }
    Flag& onlyOnce() {
      once = true;
      return *this;
    }
    Flag& allowEmpty() {
      allow_empty = true;
      return *this;
    }
    Flag& optionalValue() {
      optional_value = true;
      return *this;
    }
  };

  // A flag without a value: present sets *target to true (or calls `on`).
  Flag& toggle(std::string name, std::string help, bool* target);
  Flag& toggle(std::string name, std::string help, std::function<void()> on);
  // A text or path value, stored as given into a std::string, a std::filesystem::path or a
  // std::optional of either.
  template <class Target>
  Flag& text(std::string name, std::string value_name, std::string help, Target* target) {
    return custom(std::move(name), FlagKind::String, std::move(value_name), std::move(help), storeInto(target));
  }
  template <class Target>
  Flag& path(std::string name, std::string value_name, std::string help, Target* target) {
    return custom(std::move(name), FlagKind::Path, std::move(value_name), std::move(help), storeInto(target));
  }
  // A real number (finite) within `bounds`; `expected` overrides the message's "a number ..." part.
  Flag& number(std::string name, std::string value_name, std::string help, std::function<void(double)> sink,
               FlagBounds bounds = {}, std::string expected = {});
  Flag& number(std::string name, std::string value_name, std::string help, double* target, FlagBounds bounds = {},
               std::string expected = {});
  // A whole number of type Integer (as written, no sign for unsigned types) within `bounds`.
  template <class Integer>
  Flag& integer(std::string name, std::string value_name, std::string help, std::function<void(Integer)> sink,
                FlagBounds bounds = {}, std::string expected = {});
  template <class Integer>
  Flag& integer(std::string name, std::string value_name, std::string help, Integer* target, FlagBounds bounds = {},
                std::string expected = {}) {
    return integer<Integer>(std::move(name), std::move(value_name), std::move(help),
                            std::function<void(Integer)>([target](Integer v) { *target = v; }), bounds,
                            std::move(expected));
  }
  // One of a list of names: `fromName(value)` gives a std::optional of the value; an unknown
  // name is "unknown WHAT 'value' (NAMES)", WHAT the flag itself unless given.
  template <class Target, class FromName>
  Flag& choice(std::string name, std::string value_name, std::string help, std::string names, FromName fromName,
               Target* target, std::string what = {}) {
    if (what.empty()) what = name;
    return custom(std::move(name), FlagKind::String, std::move(value_name), std::move(help),
                  [=](const std::string& value) -> std::string {
                    const auto parsed = fromName(value);
                    if (!parsed) return "unknown " + what + " '" + value + "' (" + names + ")";
                    *target = *parsed;
                    return {};
                  });
  }
  // A flag declared by an option's table entry: named --NAME (name with '-' for '_' and '.'),
  // its help the spec's description, unit, bounds and default, its value parsed and checked by
  // the spec ("--radius must be positive, got -1"), then handed to `sink` as JSON.
  Flag& option(const options::OptionSpec& spec, std::function<void(const nlohmann::json&)> sink);
  // ... stored into a step's settings object (nested for dotted names).
  Flag& option(const options::OptionSpec& spec, nlohmann::json* settings);
  // ... or set in a typed Options struct through its table.
  template <class Options>
  Flag& option(const options::OptionTable<Options>& table, const std::string& name, Options* target) {
    const auto* field = table.find(name);
    if (!field) throw std::logic_error(table.owner() + " has no option " + name);
    return option(field->spec, [field, target](const nlohmann::json& v) { field->set(*target, v); });
  }

  // Any other value ("x,y", ...): `set` checks and stores it.
  Flag& custom(std::string name, FlagKind kind, std::string value_name, std::string help, Setter set);

  // Positional arguments, in order. Without this, one is an "unknown argument".
  void positionals(Setter take) { take_positional_ = std::move(take); }
  // ... or all of them collected, in order (std::string or std::filesystem::path).
  template <class T>
  void positionals(std::vector<T>* all) {
    take_positional_ = [all](const std::string& value) {
      all->emplace_back(value);
      return std::string();
    };
  }
  // One positional argument NAME: a second one is "more than one NAME given ('a', 'b')".
  void positional(std::string name, std::string* target);

  std::string parse(const std::vector<std::string>& args) const;

  // The flag lines for a usage text: "  --name VALUE    help", aligned, one flag a line or more
  // (no newline after the last).
  std::string help() const;

  const std::vector<Flag>& flags() const { return flags_; }

  // "a number", "a positive number", "an integer >= 0", "a number from 0 to 1", ...
  static std::string describe(FlagKind kind, const FlagBounds& bounds);
  // Whether `value` is within `bounds`.
  static bool within(double value, const FlagBounds& bounds);

 private:
  template <class Target>
  static Setter storeInto(Target* target) {
    return [target](const std::string& value) {
      *target = Target(value);
      return std::string();
    };
  }
  Flag& add(std::string name, FlagKind kind, std::string value_name, std::string help);
  const Flag* find(const std::string& name) const;

  std::vector<Flag> flags_;
  Setter take_positional_;
};

template <class Integer>
Flags::Flag& Flags::integer(std::string name, std::string value_name, std::string help,
                            std::function<void(Integer)> sink, FlagBounds bounds, std::string expected) {
  Flag& f = add(std::move(name), FlagKind::Int, std::move(value_name), std::move(help));
  if (expected.empty()) expected = describe(FlagKind::Int, bounds);
  f.set = [sink = std::move(sink), bounds, expected](const std::string& flag, const std::string& value) {
    const auto n = parseInteger<Integer>(value);
    if (!n || !within(static_cast<double>(*n), bounds)) return flag + " needs " + expected + ", got '" + value + "'";
    sink(*n);
    return std::string();
  };
  return f;
}

}  // namespace mapstation::app
