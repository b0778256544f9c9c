#include "arg_parser.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace oris::cli {

ArgParser::ArgParser(std::string command, std::string summary)
    : command_(std::move(command)), summary_(std::move(summary)) {}

void ArgParser::positional(const std::string& name, const std::string& help) {
  Spec s;
  s.name = name;
  s.help = help;
  s.is_positional = true;
  s.required = true;
  specs_.push_back(s);
}

void ArgParser::positional_list(const std::string& name, const std::string& help, int min_count) {
  Spec s;
  s.name = name;
  s.help = help;
  s.is_positional = true;
  s.is_list = true;
  s.min_count = min_count;
  specs_.push_back(s);
}

void ArgParser::option(const std::string& name, const std::string& metavar, const std::string& help, bool required,
                       const std::string& default_value) {
  Spec s;
  s.name = name;
  s.metavar = metavar;
  s.help = help;
  s.required = required;
  s.default_value = default_value;
  specs_.push_back(s);
}

void ArgParser::repeated_option(const std::string& name, const std::string& metavar, const std::string& help,
                                int min_count) {
  Spec s;
  s.name = name;
  s.metavar = metavar;
  s.help = help;
  s.is_list = true;
  s.required = min_count > 0;
  s.min_count = min_count;
  specs_.push_back(s);
}

void ArgParser::flag(const std::string& name, const std::string& help) {
  Spec s;
  s.name = name;
  s.help = help;
  s.is_flag = true;
  specs_.push_back(s);
}

const ArgParser::Spec* ArgParser::find_option(const std::string& name) const {
  for (const Spec& s : specs_)
    if (!s.is_positional && s.name == name) return &s;
  return nullptr;
}

bool ArgParser::parse(int argc, char** argv) {
  std::vector<std::string> positionals;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      std::string name = arg.substr(2), value;
      bool inline_value = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      const Spec* spec = find_option(name);
      if (!spec) throw UsageError(command_ + ": unknown option --" + name + " (see --help)");
      if (spec->is_flag) {
        if (inline_value) throw UsageError(command_ + ": --" + name + " takes no value");
        values_[name] = "1";
      } else {
        if (!inline_value) {
          if (i + 1 >= argc) throw UsageError(command_ + ": --" + name + " needs a value " + spec->metavar);
          value = argv[++i];
        }
        if (spec->is_list) lists_[name].push_back(value);
        values_[name] = value;
      }
      continue;
    }
    positionals.push_back(arg);
  }
  size_t next = 0;
  for (const Spec& s : specs_) {
    if (!s.is_positional) continue;
    if (s.is_list) {
      std::vector<std::string>& l = lists_[s.name];
      while (next < positionals.size()) l.push_back(positionals[next++]);
      if (static_cast<int>(l.size()) < s.min_count)
        throw UsageError(command_ + ": expected at least " + std::to_string(s.min_count) + " " + s.name);
      continue;
    }
    if (next >= positionals.size()) throw UsageError(command_ + ": missing argument " + s.name + " (see --help)");
    values_[s.name] = positionals[next++];
  }
  if (next < positionals.size()) throw UsageError(command_ + ": unexpected argument '" + positionals[next] + "'");
  for (const Spec& s : specs_) {
    if (s.is_positional || s.is_flag) continue;
    if (s.is_list && static_cast<int>(lists_[s.name].size()) < s.min_count)
      throw UsageError(command_ + ": expected --" + s.name + " " + s.metavar + " at least " + std::to_string(s.min_count) +
                       " times");
    if (!values_.count(s.name)) {
      if (s.required) throw UsageError(command_ + ": missing required option --" + s.name + " " + s.metavar);
      if (!s.default_value.empty()) values_[s.name] = s.default_value;
    }
  }
  return true;
}

bool ArgParser::has(const std::string& name) const { return values_.count(name) > 0; }

std::string ArgParser::get(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::string() : it->second;
}

double ArgParser::get_double(const std::string& name) const {
  std::string v = get(name);
  char* end = nullptr;
  errno = 0;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0 || !std::isfinite(d))
    throw UsageError(command_ + ": --" + name + " expects a number, got '" + v + "'");
  return d;
}

long ArgParser::get_int(const std::string& name) const {
  std::string v = get(name);
  char* end = nullptr;
  errno = 0;
  long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0)
    throw UsageError(command_ + ": --" + name + " expects an integer, got '" + v + "'");
  return n;
}

const std::vector<std::string>& ArgParser::list(const std::string& name) const {
  static const std::vector<std::string> empty;
  auto it = lists_.find(name);
  return it == lists_.end() ? empty : it->second;
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: " << command_;
  for (const Spec& s : specs_) {
    if (s.is_positional) out << (s.is_list ? " " + s.name + "..." : " " + s.name);
  }
  for (const Spec& s : specs_) {
    if (s.is_positional) continue;
    std::string text = "--" + s.name + (s.is_flag ? "" : " " + s.metavar) + (s.is_list ? " ..." : "");
    out << (s.required ? " " + text : " [" + text + "]");
  }
  out << "\n\n" << summary_ << "\n\n";
  for (const Spec& s : specs_) {
    std::string left = s.is_positional ? s.name : "--" + s.name + (s.is_flag ? "" : " " + s.metavar);
    out << "  " << left;
    if (left.size() < 26) out << std::string(26 - left.size(), ' ');
    else out << "\n" << std::string(28, ' ');
    out << s.help;
    if (!s.default_value.empty()) out << " (default " << s.default_value << ")";
    out << "\n";
  }
  out << "  --help                    this help\n";
  return out.str();
}

}  // namespace oris::cli
