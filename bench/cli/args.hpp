#pragma once
// A small declarative argument parser for the fingerbench subcommands:
//
//   ArgParser p("fingerbench replay", "Feed a recorded tactile log through a policy.");
//   p.positional("LOG", "tactile log (CSV)");
//   p.option("--thresholds", "FILE", "thresholds file (YAML)", Required::Yes);
//   p.option("--policy", "NAME", "policy to run", "paper");
//   p.repeated("--set", "KEY=VALUE", "override a configuration value");
//   p.flag("--json", "print JSON lines instead of text");
//   const Args args = p.parse(argc, argv);  // argv[0] is the subcommand's name
//
// `--name value` and `--name=value` are both accepted; `--` ends the options. `--help` (or -h)
// throws HelpRequested with the usage text (the CLI prints it and exits 0); an unknown option, a
// missing value or a missing required argument throws UsageError (the CLI exits 2).
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fingerbench::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HelpRequested {
  std::string usage;
};

enum class Required : bool { No = false, Yes = true };

// The parsed command line; lookups by the names given to the parser ("LOG", "--policy").
class Args {
 public:
  // A positional or an option with a value (its default when not given).
  const std::string& get(std::string_view name) const;
  std::optional<std::string> find(std::string_view name) const;
  bool flag(std::string_view name) const;
  std::span<const std::string> all(std::string_view name) const;  // a repeated option
  // Typed values; a malformed value is a UsageError naming the option.
  double number(std::string_view name) const;
  std::int64_t integer(std::string_view name) const;

 private:
  friend class ArgParser;
  std::map<std::string, std::string, std::less<>> values_;
  std::map<std::string, std::vector<std::string>, std::less<>> repeated_;
  std::map<std::string, bool, std::less<>> flags_;
};

class ArgParser {
 public:
  ArgParser(std::string program, std::string summary);

  ArgParser& positional(std::string name, std::string help, Required required = Required::Yes);
  // An option with a value: required, or optional with a default (empty = none).
  ArgParser& option(std::string name, std::string metavar, std::string help,
                    Required required = Required::No);
  ArgParser& option(std::string name, std::string metavar, std::string help,
                    std::string default_value);
  ArgParser& repeated(std::string name, std::string metavar, std::string help);
  ArgParser& flag(std::string name, std::string help);
  // Free text appended to the usage (examples, notes).
  ArgParser& epilog(std::string text);

  Args parse(int argc, char** argv) const;
  std::string usage() const;

 private:
  enum class Kind { Positional, Value, Repeated, Flag };
  struct Spec {
    Kind kind;
    std::string name;
    std::string metavar;
    std::string help;
    Required required = Required::No;
    std::optional<std::string> default_value;
  };
  ArgParser& add(Spec spec);
  const Spec* find_option(std::string_view name) const;

  std::string program_;
  std::string summary_;
  std::string epilog_;
  std::vector<Spec> specs_;
};

}  // namespace fingerbench::cli
