#pragma once
// The CLI's tiny argument parser: --name VALUE options, --flag switches,
// positionals, and a generated --help per subcommand.
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace midhmi::cli {

/// Wrong command line; main() prints it with the usage hint and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(std::string command, std::string summary);
  // The bound options' readers refer to this object: it stays where it was made.
  Args(const Args&) = delete;
  Args& operator=(const Args&) = delete;

  /// --name VALUE. Without a default the option is optional unless `required`.
  Args& option(const std::string& name, const std::string& value_name, const std::string& help,
               std::optional<std::string> default_value = std::nullopt, bool required = false);
  Args& required(const std::string& name, const std::string& value_name, const std::string& help) {
    return option(name, value_name, help, std::nullopt, true);
  }
  /// --name VALUE read into `*target` once parse() succeeds. The default is
  /// `*target`'s value as the library set it (one source of truth for the
  /// defaults); an empty string or list shows none and is left as it is.
  Args& option(const std::string& name, const std::string& value_name, const std::string& help, double* target,
               bool required = false);
  Args& option(const std::string& name, const std::string& value_name, const std::string& help, std::string* target);
  Args& option(const std::string& name, const std::string& value_name, const std::string& help,
               std::optional<std::string>* target);
  Args& option(const std::string& name, const std::string& value_name, const std::string& help,
               std::vector<std::string>* target);
  /// --name, a switch.
  Args& flag(const std::string& name, const std::string& help);
  /// --name, a switch that sets `*target` to true when given.
  Args& flag(const std::string& name, const std::string& help, bool* target);
  /// A positional argument, in order.
  Args& positional(const std::string& name, const std::string& help, bool required = true);
  /// Free text appended to --help (examples, column lists).
  Args& epilog(const std::string& text);

  /// Parses argv (argv[0] is the subcommand). Returns false when --help was
  /// asked for and printed to `out`. Throws UsageError.
  bool parse(int argc, char** argv, std::ostream& out);

  bool has(const std::string& name) const;  // a flag was given, or an option has a value
  std::string get(const std::string& name) const;
  std::optional<std::string> get_optional(const std::string& name) const;
  double get_double(const std::string& name) const;
  long get_int(const std::string& name) const;
  /// An option given as a comma-separated list (and/or repeated).
  std::vector<std::string> get_list(const std::string& name) const;
  /// One of the allowed words.
  std::string get_choice(const std::string& name, const std::vector<std::string>& allowed) const;

  std::string help() const;
  const std::string& command() const { return command_; }

 private:
  struct Spec {
    std::string value_name;  // empty for flags
    std::string help;
    std::optional<std::string> default_value;
    bool required = false;
    bool is_flag = false;
  };
  struct Positional {
    std::string name, help;
    bool required;
  };
  std::string command_, summary_, epilog_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::vector<Positional> positionals_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::function<void()>> readers_;  // of the bound options, run at the end of parse()
};

}  // namespace midhmi::cli
