#include "args.hpp"

#include <charconv>
#include <ostream>
#include <sstream>

#include "midhmi/core/number_format.hpp"

namespace midhmi::cli {

namespace {
std::vector<std::string> split_list(const std::string& v) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= v.size()) {
    const std::size_t comma = v.find(',', start);
    const std::string item = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}
}  // namespace

Args::Args(std::string command, std::string summary) : command_(std::move(command)), summary_(std::move(summary)) {}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help,
                   std::optional<std::string> default_value, bool required) {
  order_.push_back(name);
  specs_[name] = Spec{value_name, help, std::move(default_value), required, false};
  return *this;
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help, double* target,
                   bool required) {
  option(name, value_name, help, required ? std::nullopt : std::optional(format_number(*target)), required);
  readers_.push_back([this, name, target] { *target = get_double(name); });
  return *this;
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help,
                   std::string* target) {
  option(name, value_name, help, target->empty() ? std::nullopt : std::optional(*target));
  readers_.push_back([this, name, target] {
    if (auto v = get_optional(name)) *target = *v;
  });
  return *this;
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help,
                   std::optional<std::string>* target) {
  option(name, value_name, help, *target);
  readers_.push_back([this, name, target] { *target = get_optional(name); });
  return *this;
}

Args& Args::option(const std::string& name, const std::string& value_name, const std::string& help,
                   std::vector<std::string>* target) {
  std::optional<std::string> shown;
  for (const auto& item : *target) shown = (shown ? *shown + "," : "") + item;
  option(name, value_name, help, shown);
  readers_.push_back([this, name, target] {
    if (has(name)) *target = get_list(name);
  });
  return *this;
}

Args& Args::flag(const std::string& name, const std::string& help, bool* target) {
  flag(name, help);
  readers_.push_back([this, name, target] {
    if (has(name)) *target = true;
  });
  return *this;
}

Args& Args::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  specs_[name] = Spec{"", help, std::nullopt, false, true};
  return *this;
}

Args& Args::positional(const std::string& name, const std::string& help, bool required) {
  positionals_.push_back({name, help, required});
  return *this;
}

Args& Args::epilog(const std::string& text) {
  epilog_ = text;
  return *this;
}

bool Args::parse(int argc, char** argv, std::ostream& out) {
  std::size_t next_positional = 0;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      out << help();
      return false;
    }
    if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::optional<std::string> inline_value;
      if (auto eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      auto it = specs_.find(name);
      if (it == specs_.end()) throw UsageError("unknown option --" + name);
      if (it->second.is_flag) {
        if (inline_value) throw UsageError("--" + name + " takes no value");
        values_[name].push_back("1");
      } else if (inline_value) {
        values_[name].push_back(*inline_value);
      } else {
        if (i + 1 >= argc) throw UsageError("--" + name + " needs a value (" + it->second.value_name + ")");
        values_[name].push_back(argv[++i]);
      }
      continue;
    }
    if (next_positional >= positionals_.size()) throw UsageError("unexpected argument '" + a + "'");
    values_[positionals_[next_positional++].name].push_back(a);
  }
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    if (s.required && !values_.count(name)) throw UsageError("missing required option --" + name);
  }
  for (std::size_t k = next_positional; k < positionals_.size(); ++k) {
    if (positionals_[k].required) throw UsageError("missing argument " + positionals_[k].name);
  }
  for (const auto& read : readers_) read();
  return true;
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> Args::get_optional(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second.back();
  if (auto it = specs_.find(name); it != specs_.end() && it->second.default_value) return it->second.default_value;
  return std::nullopt;
}

std::string Args::get(const std::string& name) const {
  if (auto v = get_optional(name)) return *v;
  throw UsageError("missing --" + name);
}

double Args::get_double(const std::string& name) const {
  const std::string v = get(name);
  double d = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (ec != std::errc() || p != v.data() + v.size()) throw UsageError("--" + name + ": '" + v + "' is not a number");
  return d;
}

long Args::get_int(const std::string& name) const {
  const std::string v = get(name);
  long d = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (ec != std::errc() || p != v.data() + v.size()) throw UsageError("--" + name + ": '" + v + "' is not an integer");
  return d;
}

std::vector<std::string> Args::get_list(const std::string& name) const {
  std::vector<std::string> out;
  auto it = values_.find(name);
  if (it == values_.end()) {
    if (auto d = get_optional(name)) return split_list(*d);
    return out;
  }
  for (const auto& v : it->second) {
    for (auto& item : split_list(v)) out.push_back(std::move(item));
  }
  return out;
}

std::string Args::get_choice(const std::string& name, const std::vector<std::string>& allowed) const {
  const std::string v = get(name);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  throw UsageError("--" + name + ": '" + v + "' is not one of " + list);
}

std::string Args::help() const {
  std::ostringstream os;
  os << "usage: midhmi " << command_;
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    std::string item = "--" + name + (s.is_flag ? "" : " " + s.value_name);
    os << " " << (s.required ? item : "[" + item + "]");
  }
  for (const auto& p : positionals_) os << " " << (p.required ? p.name : "[" + p.name + "]");
  os << "\n\n" << summary_ << "\n";
  if (!positionals_.empty() || !order_.empty()) os << "\n";
  for (const auto& p : positionals_) os << "  " << p.name << "\n      " << p.help << "\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    os << "  --" << name << (s.is_flag ? "" : " " + s.value_name) << "\n      " << s.help;
    if (s.default_value) os << " (default: " << *s.default_value << ")";
    os << "\n";
  }
  if (!epilog_.empty()) os << "\n" << epilog_ << (epilog_.back() == '\n' ? "" : "\n");
  return os.str();
}

}  // namespace midhmi::cli
