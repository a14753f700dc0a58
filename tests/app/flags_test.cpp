// The subcommands' flag parser (app/flags.hpp): both value spellings, toggles, positionals, and
// one clear message naming the flag and the bad value for every way a command line can be wrong.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flags.hpp"

namespace mapstation::app {
namespace {

struct Parsed {
  std::string session, out;
  double radius = 0.25;
  int threads = 0;
  std::uint64_t seed = 1;
  bool force = false;
  std::string method = "icp";
  std::vector<std::string> files;
};

Flags declare(Parsed& p) {
  Flags f;
  f.positional("SESSION", &p.session);
  f.path("-o", "FILE", "output file", &p.out).alias("--output");
  f.number("--radius", "R", "radius in metres", &p.radius, FlagBounds::positive());
  f.integer<int>("--threads", "N", "0 = all cores", &p.threads, FlagBounds::between(0, 64));
  f.integer<std::uint64_t>("--seed", "N", "seed", &p.seed).onlyOnce();
  f.toggle("--force", "replace", &p.force);
  f.custom("--method", FlagKind::String, "NAME", "icp or ndt\nthe second line", [&p](const std::string& v) {
    if (v != "icp" && v != "ndt") return "unknown method '" + v + "' (icp, ndt)";
    p.method = v;
    return std::string();
  });
  return f;
}

std::string parse(const std::vector<std::string>& args, Parsed& p) { return declare(p).parse(args); }

TEST(Flags, TakesBothValueSpellingsTogglesAndAPositional) {
  Parsed p;
  EXPECT_EQ(parse({"--radius", "0.5", "sess", "--threads=4", "-o", "out.txt", "--force", "--method=ndt"}, p), "");
  EXPECT_EQ(p.session, "sess");
  EXPECT_DOUBLE_EQ(p.radius, 0.5);
  EXPECT_EQ(p.threads, 4);
  EXPECT_EQ(p.out, "out.txt");
  EXPECT_TRUE(p.force);
  EXPECT_EQ(p.method, "ndt");
}

TEST(Flags, AnAliasAndAValueStartingWithADashAreTaken) {
  Parsed p;
  EXPECT_EQ(parse({"--output", "-weird-name", "s"}, p), "");
  EXPECT_EQ(p.out, "-weird-name");
  // "--flag=value" only for long flags: "-o=x" is not a flag.
  Parsed q;
  EXPECT_EQ(parse({"-o=x"}, q), "unknown option '-o=x'");
}

TEST(Flags, UnknownFlagIsNamedAsGiven) {
  Parsed p;
  EXPECT_EQ(parse({"s", "--radus", "1"}, p), "unknown option '--radus'");
  EXPECT_EQ(parse({"--radus=1"}, p), "unknown option '--radus=1'");
}

TEST(Flags, MissingOrEmptyValueNamesTheFlag) {
  // (A fresh target each time: a second SESSION would be the first problem.)
  Parsed a, b, c, d;
  EXPECT_EQ(parse({"s", "--radius"}, a), "--radius needs a value");
  EXPECT_EQ(parse({"s", "--radius="}, b), "--radius needs a value");
  EXPECT_EQ(parse({"s", "-o", ""}, c), "-o needs a value");
  EXPECT_EQ(parse({"--force=yes"}, d), "--force takes no value, got 'yes'");
}

TEST(Flags, BadNumbersNameTheFlagAndTheValue) {
  Parsed p;
  EXPECT_EQ(parse({"--radius", "abc"}, p), "--radius needs a positive number, got 'abc'");
  EXPECT_EQ(parse({"--radius", "1.5m"}, p), "--radius needs a positive number, got '1.5m'");
  EXPECT_EQ(parse({"--radius", "nan"}, p), "--radius needs a positive number, got 'nan'");
  EXPECT_EQ(parse({"--threads", "2.5"}, p), "--threads needs an integer from 0 to 64, got '2.5'");
  EXPECT_EQ(parse({"--seed", "-1"}, p), "--seed needs an integer, got '-1'");
  EXPECT_EQ(parse({"--method", "gicp"}, p), "unknown method 'gicp' (icp, ndt)");
  EXPECT_DOUBLE_EQ(parse({"--radius", "+2"}, p).empty() ? p.radius : 0.0, 2.0);  // a leading '+' is a number
}

TEST(Flags, OutOfRangeValuesAreRefused) {
  Parsed p;
  EXPECT_EQ(parse({"--radius", "0"}, p), "--radius needs a positive number, got '0'");
  EXPECT_EQ(parse({"--radius=-0.1"}, p), "--radius needs a positive number, got '-0.1'");
  EXPECT_EQ(parse({"--threads", "65"}, p), "--threads needs an integer from 0 to 64, got '65'");
  EXPECT_EQ(parse({"--threads", "-1"}, p), "--threads needs an integer from 0 to 64, got '-1'");
  EXPECT_EQ(parse({"--threads", "64"}, p), "");
  EXPECT_EQ(p.threads, 64);
}

TEST(Flags, RepeatedFlagsTakeTheLastUnlessOnlyOnce) {
  Parsed p;
  EXPECT_EQ(parse({"--radius", "1", "--radius=2"}, p), "");
  EXPECT_DOUBLE_EQ(p.radius, 2.0);
  Parsed q;
  EXPECT_EQ(parse({"--seed", "1", "--seed", "2"}, q), "--seed is given twice");
}

TEST(Flags, PositionalArguments) {
  Parsed p;
  EXPECT_EQ(parse({"a", "b"}, p), "more than one SESSION given ('a', 'b')");
  Parsed lone_dash;
  EXPECT_EQ(parse({"-"}, lone_dash), "");  // "-" is an argument (stdin, by convention), not a flag
  EXPECT_EQ(lone_dash.session, "-");

  Parsed many;
  Flags f;
  f.positionals(&many.files);
  EXPECT_EQ(f.parse({"x.pcd", "y.pcd", "z.pcd"}), "");
  EXPECT_EQ(many.files, (std::vector<std::string>{"x.pcd", "y.pcd", "z.pcd"}));

  Flags none;  // a command without positional arguments
  EXPECT_EQ(none.parse({"stray"}), "unknown argument 'stray'");
}

TEST(Flags, OptionalValueTakesTheNextArgumentOnlyWhenItIsNoFlag) {
  std::vector<std::string> got;
  bool force = false;
  Flags f;
  f.custom("--map", FlagKind::Path, "FILE", "map", [&got](const std::string& v) {
     got.push_back(v);
     return std::string();
   }).optionalValue();
  f.toggle("--force", "replace", &force);
  EXPECT_EQ(f.parse({"--map", "m.pcd", "--map", "--force", "--map=x.ply", "--map"}), "");
  EXPECT_EQ(got, (std::vector<std::string>{"m.pcd", "", "x.ply", ""}));
  EXPECT_TRUE(force);
}

TEST(Flags, ChoiceNamesTheFlagOrWhatItChooses) {
  const auto fromName = [](const std::string& v) -> std::optional<int> {
    if (v == "one") return 1;
    if (v == "two") return 2;
    return std::nullopt;
  };
  int a = 0, b = 0;
  Flags f;
  f.choice("--count", "NAME", "how many", "one, two", fromName, &a);
  f.choice("--other", "NAME", "how many more", "one, two", fromName, &b, "number");
  EXPECT_EQ(f.parse({"--count", "two", "--other=one"}), "");
  EXPECT_EQ(a, 2);
  EXPECT_EQ(b, 1);
  EXPECT_EQ(f.parse({"--count", "three"}), "unknown --count 'three' (one, two)");
  EXPECT_EQ(f.parse({"--other", "three"}), "unknown number 'three' (one, two)");
}

TEST(Flags, HelpListsEveryFlagAligned) {
  Parsed p;
  const std::string help = declare(p).help();
  EXPECT_EQ(help,
            "  -o, --output FILE  output file\n"
            "  --radius R         radius in metres\n"
            "  --threads N        0 = all cores\n"
            "  --seed N           seed\n"
            "  --force            replace\n"
            "  --method NAME      icp or ndt\n"
            "                     the second line");
}

TEST(Flags, DescribesBounds) {
  EXPECT_EQ(Flags::describe(FlagKind::Double, {}), "a number");
  EXPECT_EQ(Flags::describe(FlagKind::Int, FlagBounds::atLeast(1)), "an integer >= 1");
  EXPECT_EQ(Flags::describe(FlagKind::Double, FlagBounds::positive()), "a positive number");
  EXPECT_EQ(Flags::describe(FlagKind::Double, FlagBounds::between(0, 0.9)), "a number from 0 to 0.9");
}

}  // namespace
}  // namespace mapstation::app

using mapstation::app::Flags;
namespace {
struct TableToy {
  double radius = 0.25;
  int count = 3;
  std::vector<double> stages = {1.5, 0.5};
};
}  // namespace

// Flags declared from an option table: named, helped, parsed and bounded by the table.
TEST(Flags, OptionFlagsComeFromTheTable) {
  using mapstation::options::Range;
  mapstation::options::OptionTable<TableToy> table("toy", TableToy{});
  table.add(mapstation::options::option("radius", "coverage radius", "m", Range::positive()),
            [](TableToy& t) -> auto& { return t.radius; })
      .alias("r_old");
  table.add(mapstation::options::option("count", "how many", "", Range::between(1, 6)),
            [](TableToy& t) -> auto& { return t.count; });
  table.add(mapstation::options::option("stages", "coarse to fine", "m", Range::positive()),
            [](TableToy& t) -> auto& { return t.stages; });
  TableToy typed;
  nlohmann::json settings = nlohmann::json::object();
  Flags f;
  f.option(table, "radius", &typed);
  f.option(table, "stages", &typed);
  f.option(table.find("count")->spec, &settings);
  EXPECT_EQ(f.parse({"--radius", "0.5", "--count=4", "--stages", "2,1,0.5"}), "");
  EXPECT_DOUBLE_EQ(typed.radius, 0.5);
  EXPECT_EQ(typed.stages, (std::vector<double>{2, 1, 0.5}));
  EXPECT_EQ(settings, (nlohmann::json{{"count", 4}}));
  EXPECT_EQ(f.parse({"--r-old", "0.75"}), "");  // the old name is an alias flag
  EXPECT_DOUBLE_EQ(typed.radius, 0.75);
  EXPECT_EQ(f.parse({"--count", "150000"}), "--count must be in [1, 6], got 150000");
  EXPECT_EQ(f.parse({"--radius", "-1"}), "--radius must be positive, got -1.0");
  EXPECT_EQ(f.parse({"--count", "2.5"}), "--count must be an integer");
  const std::string help = f.help();
  EXPECT_NE(help.find("--radius, --r-old X"), std::string::npos) << help;
  EXPECT_NE(help.find("coverage radius (m; positive), default 0.25"), std::string::npos) << help;
  EXPECT_NE(help.find("how many (in [1, 6]), default 3"), std::string::npos) << help;
  EXPECT_NE(help.find("default 1.5,0.5"), std::string::npos) << help;
}
