// The CLI's argument parser: options bound to the library's option structs
// take their defaults from the structs and are read back once parsing
// succeeds; wrong values are usage errors that name the option.
#include <gtest/gtest.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "thrown_message.hpp"

namespace midhmi::cli {
namespace {

struct Options {
  double scale = 2.5;
  bool loud = false;
  std::string prefix = "emg";
  std::string subject;
  std::optional<std::string> column;
  std::vector<std::string> names = {"a", "b"};
};

bool parse(Args& args, std::vector<std::string> words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  std::ostringstream out;
  return args.parse(int(argv.size()), argv.data(), out);
}

// Every kind of bound option, declared once; Args stays where it was made
// (its readers refer to it), so the test cases use this object in place.
struct BoundArgs {
  Options o;
  Args args{"test", "bound options"};
  BoundArgs() {
    args.option("scale", "X", "a number", &o.scale)
        .flag("loud", "a switch", &o.loud)
        .option("prefix", "TEXT", "a string with a default", &o.prefix)
        .option("subject", "NAME", "a string without one", &o.subject)
        .option("column", "NAME", "an optional string", &o.column)
        .option("names", "LIST", "a list", &o.names);
  }
};

TEST(Args, BoundOptionsShowTheStructsDefaults) {
  BoundArgs b;
  const std::string help = b.args.help();
  EXPECT_NE(help.find("a number (default: 2.5)"), std::string::npos) << help;
  EXPECT_NE(help.find("a string with a default (default: emg)"), std::string::npos) << help;
  EXPECT_NE(help.find("a string without one\n"), std::string::npos) << help;
  EXPECT_NE(help.find("a list (default: a,b)"), std::string::npos) << help;
}

TEST(Args, BoundOptionsKeepTheirDefaultsWhenNotGiven) {
  BoundArgs b;
  const Options& o = b.o;
  ASSERT_TRUE(parse(b.args, {"test"}));
  EXPECT_EQ(o.scale, 2.5);
  EXPECT_FALSE(o.loud);
  EXPECT_EQ(o.prefix, "emg");
  EXPECT_EQ(o.subject, "");
  EXPECT_FALSE(o.column.has_value());
  EXPECT_EQ(o.names, (std::vector<std::string>{"a", "b"}));
}

TEST(Args, BoundOptionsReadTheCommandLine) {
  BoundArgs b;
  const Options& o = b.o;
  ASSERT_TRUE(parse(b.args, {"test", "--scale", "0.125", "--loud", "--prefix=ch", "--subject", "S7", "--column", "force",
                           "--names", "x,y", "--names", "z"}));
  EXPECT_EQ(o.scale, 0.125);
  EXPECT_TRUE(o.loud);
  EXPECT_EQ(o.prefix, "ch");
  EXPECT_EQ(o.subject, "S7");
  EXPECT_EQ(o.column, std::optional<std::string>("force"));
  EXPECT_EQ(o.names, (std::vector<std::string>{"x", "y", "z"}));
}

TEST(Args, ABoundRequiredNumberMustBeGivenAndBeANumber) {
  double rate = 0;
  Args args("test", "a required number");
  args.option("rate", "HZ", "a rate", &rate, true);
  EXPECT_EQ(args.help().find("(default:"), std::string::npos);
  EXPECT_EQ(test::thrown_message<UsageError>([&] { parse(args, {"test"}); }),
            "missing required option --rate");
  EXPECT_EQ(test::thrown_message<UsageError>([&] {
              parse(args, {"test", "--rate", "2k"});
            }),
            "--rate: '2k' is not a number");
  EXPECT_EQ(rate, 0.0);  // nothing is written when parsing fails
  ASSERT_TRUE(parse(args, {"test", "--rate", "2000"}));
  EXPECT_EQ(rate, 2000.0);
}

TEST(Args, HelpReturnsFalseAndBindsNothing) {
  double scale = 1.0;
  Args args("test", "help");
  args.option("scale", "X", "a number", &scale);
  EXPECT_FALSE(parse(args, {"test", "--scale", "3", "--help"}));
  EXPECT_EQ(scale, 1.0);
}

}  // namespace
}  // namespace midhmi::cli
