#include "args.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

namespace fingerbench::cli {

const std::string& Args::get(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("missing " + std::string(name));
  return it->second;
}

std::optional<std::string> Args::find(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

bool Args::flag(std::string_view name) const {
  const auto it = flags_.find(name);
  return it != flags_.end() && it->second;
}

std::span<const std::string> Args::all(std::string_view name) const {
  const auto it = repeated_.find(name);
  if (it == repeated_.end()) return {};
  return it->second;
}

double Args::number(std::string_view name) const {
  const std::string& s = get(name);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(std::string(name) + ": expected a number, got '" + s + "'");
  return v;
}

std::int64_t Args::integer(std::string_view name) const {
  const std::string& s = get(name);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty())
    throw UsageError(std::string(name) + ": expected an integer, got '" + s + "'");
  return v;
}

ArgParser::ArgParser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

ArgParser& ArgParser::add(Spec spec) {
  specs_.push_back(std::move(spec));
  return *this;
}

ArgParser& ArgParser::positional(std::string name, std::string help, Required required) {
  return add({Kind::Positional, std::move(name), {}, std::move(help), required, std::nullopt});
}

ArgParser& ArgParser::option(std::string name, std::string metavar, std::string help,
                             Required required) {
  return add(
      {Kind::Value, std::move(name), std::move(metavar), std::move(help), required, std::nullopt});
}

ArgParser& ArgParser::option(std::string name, std::string metavar, std::string help,
                             std::string default_value) {
  return add({Kind::Value, std::move(name), std::move(metavar), std::move(help), Required::No,
              std::move(default_value)});
}

ArgParser& ArgParser::repeated(std::string name, std::string metavar, std::string help) {
  return add({Kind::Repeated, std::move(name), std::move(metavar), std::move(help), Required::No,
              std::nullopt});
}

ArgParser& ArgParser::flag(std::string name, std::string help) {
  return add({Kind::Flag, std::move(name), {}, std::move(help), Required::No, std::nullopt});
}

ArgParser& ArgParser::epilog(std::string text) {
  epilog_ = std::move(text);
  return *this;
}

const ArgParser::Spec* ArgParser::find_option(std::string_view name) const {
  for (const Spec& s : specs_)
    if (s.kind != Kind::Positional && s.name == name) return &s;
  return nullptr;
}

Args ArgParser::parse(int argc, char** argv) const {
  Args args;
  std::vector<const Spec*> positionals;
  for (const Spec& s : specs_) {
    if (s.kind == Kind::Positional) positionals.push_back(&s);
    if (s.default_value) args.values_[s.name] = *s.default_value;
  }
  const auto usage_error = [&](const std::string& what) {
    return UsageError(program_ + ": " + what + " (see --help)");
  };
  std::size_t next_positional = 0;
  bool options_ended = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    if (!options_ended && (arg == "--help" || arg == "-h")) throw HelpRequested{usage()};
    if (!options_ended && arg == "--") {
      options_ended = true;
      continue;
    }
    if (!options_ended && arg.size() > 1 && arg.starts_with('-')) {
      const std::size_t eq = arg.find('=');
      const std::string_view name = arg.substr(0, eq);
      const Spec* spec = find_option(name);
      if (!spec) throw usage_error("unknown option '" + std::string(name) + "'");
      if (spec->kind == Kind::Flag) {
        if (eq != std::string_view::npos)
          throw usage_error("option " + spec->name + " takes no value");
        args.flags_[spec->name] = true;
        continue;
      }
      std::string value;
      if (eq != std::string_view::npos) {
        value = std::string(arg.substr(eq + 1));
      } else {
        if (i + 1 >= argc) throw usage_error("option " + spec->name + " needs a " + spec->metavar);
        value = argv[++i];
      }
      if (spec->kind == Kind::Repeated)
        args.repeated_[spec->name].push_back(std::move(value));
      else
        args.values_[spec->name] = std::move(value);
      continue;
    }
    if (next_positional >= positionals.size())
      throw usage_error("unexpected argument '" + std::string(arg) + "'");
    args.values_[positionals[next_positional++]->name] = std::string(arg);
  }
  for (const Spec& s : specs_) {
    if (s.required == Required::Yes && !args.values_.contains(s.name))
      throw usage_error(s.kind == Kind::Positional ? "missing argument " + s.name
                                                   : "missing required option " + s.name);
  }
  return args;
}

std::string ArgParser::usage() const {
  std::ostringstream out;
  out << "usage: " << program_;
  bool has_options = false;
  for (const Spec& s : specs_) {
    if (s.kind != Kind::Positional && s.required == Required::No) has_options = true;
    if (s.kind == Kind::Value && s.required == Required::Yes)
      out << ' ' << s.name << ' ' << s.metavar;
  }
  if (has_options) out << " [options]";
  for (const Spec& s : specs_) {
    if (s.kind != Kind::Positional) continue;
    out << ' ' << (s.required == Required::Yes ? s.name : "[" + s.name + "]");
  }
  out << "\n\n" << summary_ << "\n";
  const auto left = [](const Spec& s) {
    switch (s.kind) {
      case Kind::Positional:
        return s.name;
      case Kind::Flag:
        return s.name;
      case Kind::Value:
        return s.name + " " + s.metavar;
      case Kind::Repeated:
        return s.name + " " + s.metavar + " (repeatable)";
    }
    return s.name;
  };
  std::size_t width = std::string("-h, --help").size();
  for (const Spec& s : specs_) width = std::max(width, left(s).size());
  const auto row = [&](const std::string& l, const std::string& help) {
    out << "  " << l << std::string(width + 2 - l.size(), ' ') << help << '\n';
  };
  bool any_positional = false;
  for (const Spec& s : specs_) any_positional = any_positional || s.kind == Kind::Positional;
  if (any_positional) {
    out << "\narguments:\n";
    for (const Spec& s : specs_)
      if (s.kind == Kind::Positional) row(left(s), s.help);
  }
  out << "\noptions:\n";
  for (const Spec& s : specs_) {
    if (s.kind == Kind::Positional) continue;
    std::string help = s.help;
    if (s.required == Required::Yes) help += " (required)";
    if (s.default_value && !s.default_value->empty())
      help += " [default: " + *s.default_value + "]";
    row(left(s), help);
  }
  row("-h, --help", "show this help and exit");
  if (!epilog_.empty()) out << '\n' << epilog_ << (epilog_.ends_with('\n') ? "" : "\n");
  return out.str();
}

}  // namespace fingerbench::cli
