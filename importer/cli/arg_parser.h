// ArgParser: the flag parser every `oris` subcommand uses, so `--help`, bad usage (exit 2) and value
// checks behave the same everywhere (spec/cli.md).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace oris::cli {

// Bad usage: an unknown flag, a missing value or argument. The command exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  // `command` is the full name ("oris rig from-obj"), `summary` one line of what it does.
  ArgParser(std::string command, std::string summary);

  // A required positional argument, in order.
  void positional(const std::string& name, const std::string& help);
  // A repeatable positional argument after the others (at least `min_count` of them).
  void positional_list(const std::string& name, const std::string& help, int min_count = 1);
  // `--name VALUE`. Required options have no default.
  void option(const std::string& name, const std::string& metavar, const std::string& help,
              bool required = false, const std::string& default_value = "");
  // `--name VALUE` that may be given again and again (at least `min_count` times): list(name).
  void repeated_option(const std::string& name, const std::string& metavar, const std::string& help, int min_count = 0);
  // `--name` with no value.
  void flag(const std::string& name, const std::string& help);

  // Parses argv (argv[0] is the subcommand's last word). Returns false when --help was asked for (the
  // help is printed on stdout). Throws UsageError on bad usage.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;  // option given (or has a default), or flag set
  std::string get(const std::string& name) const;
  double get_double(const std::string& name) const;  // finite, else UsageError
  long get_int(const std::string& name) const;       // integer, else UsageError
  const std::vector<std::string>& list(const std::string& name) const;  // a positional list or repeated option

  std::string help() const;

 private:
  struct Spec {
    std::string name, metavar, help, default_value;
    bool is_flag = false, required = false, is_list = false, is_positional = false;
    int min_count = 0;
  };
  const Spec* find_option(const std::string& name) const;

  std::string command_, summary_;
  std::vector<Spec> specs_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> lists_;
};

}  // namespace oris::cli
