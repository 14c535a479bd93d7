// SPDX-License-Identifier: Apache-2.0
#include "hk/common/config_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

// toml++ header-only, without exceptions (parse results instead), in this file only.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include "hk/common/atomic_file.hpp"
#include "hk/common/robot_name.hpp"

namespace hk::common {
namespace {

// The tables a scenario file may hold (config_file.hpp).
constexpr std::string_view kDaemonTables[] = {"plant", "controller", "monitor"};
constexpr std::string_view kOtherTables[] = {"experiment", "schedule"};

[[noreturn]] void refuse(const std::string& where, std::size_t line, const std::string& what) {
  throw std::runtime_error(where + " line " + std::to_string(line) + ": " + what);
}

std::size_t line_of(const toml::node& n) { return n.source().begin.line; }

toml::table parse(std::string_view text, const std::string& where) {
  if (text.size() > kMaxConfigBytes) {
    throw std::runtime_error(where + ": larger than " + std::to_string(kMaxConfigBytes) + " bytes");
  }
  // ASCII only, before toml++ sees it: toml++ 3.3.0 reaches an "unreachable" point (undefined
  // behaviour) on some non-ASCII characters, such as U+0140 (found by tests/fuzz/config_fuzz,
  // kept as corpus/config/crash-toml-unicode-*). Keys and values here are ASCII anyway.
  std::size_t line = 1;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte == '\n') ++line;
    if ((byte < 0x20 && byte != '\t' && byte != '\n' && byte != '\r') || byte >= 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", byte);
      refuse(where, line, std::string("a config file is ASCII text (a byte ") + hex + ")");
    }
  }
  // One level of tables and plain keys: a header or key with dots ([a.b.c], a.b = 1) nests, and
  // toml++ recurses once per level (32,000 levels fit in 64 KiB and overflowed a small stack).
  line = 1;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
    const std::size_t eq = l.find('=');
    const std::string_view head =
        !l.empty() && l.front() == '['
            ? l.substr(0, l.find(']'))
            : (eq == std::string_view::npos ? std::string_view{} : l.substr(0, eq));
    if (!l.empty() && l.front() != '#' && head.find('.') != std::string_view::npos) {
      refuse(where, line,
             "tables and keys are single names, not dotted paths ('" + log_excerpt(head) + "')");
    }
    start = end + 1;
    ++line;
  }
  toml::parse_result result = toml::parse(text, where);
  if (!result) {
    const toml::parse_error& e = result.error();
    refuse(where, e.source().begin.line, log_excerpt(e.description(), 160));
  }
  return std::move(result).table();
}

// A number as the command line would spell it: the shortest of 15, 16 or 17 digits that reads
// back as the same double.
std::string number_text(double v) {
  char text[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

// A scalar's text; refuses arrays, tables and dates.
std::string scalar_text(const toml::node& n, const std::string& where, const std::string& key) {
  if (const auto* s = n.as_string()) {
    const std::string& v = s->get();
    for (char c : v) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        refuse(where, line_of(n), "'" + key + "': a string without control characters");
      }
    }
    return v;
  }
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* d = n.as_floating_point()) return number_text(d->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  refuse(where, line_of(n), "'" + key + "': a flag's value is a string, a number or a boolean");
}

std::string flag_name(std::string_view key, const std::string& where, std::size_t line) {
  std::string name(key);
  if (name.empty()) refuse(where, line, "an empty key");
  for (char& c : name) {
    if (c == '_') c = '-';
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) {
      refuse(where, line,
             "a flag name is lower-case letters, digits and - ('" + log_excerpt(key) + "')");
    }
  }
  return name;
}

bool one_of(std::string_view name, const std::string_view* begin, const std::string_view* end) {
  for (const auto* p = begin; p != end; ++p) {
    if (*p == name) return true;
  }
  return false;
}

void add_flag(std::string_view key, const toml::node& node, const std::string& where,
              std::vector<ConfigEntry>& out) {
  const std::size_t line = line_of(node);
  if (out.size() >= kMaxConfigEntries) {
    refuse(where, line, "more than " + std::to_string(kMaxConfigEntries) + " flags");
  }
  ConfigEntry e;
  e.name = flag_name(key, where, line);
  e.value = scalar_text(node, where, e.name);
  e.line = line;
  out.push_back(std::move(e));
}

// A table's entries in the order of the file (toml++ keeps them sorted by key).
std::vector<std::pair<std::string_view, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<std::string_view, const toml::node*>> entries;
  for (const auto& [key, node] : t) entries.emplace_back(key.str(), &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto la = a.second->source().begin, lb = b.second->source().begin;
    return la.line != lb.line ? la.line < lb.line : la.column < lb.column;
  });
  return entries;
}

}  // namespace

std::vector<ConfigEntry> parse_config_text(std::string_view text, const std::string& where,
                                           std::string_view section) {
  const toml::table root = parse(text, where);
  std::vector<ConfigEntry> out;
  for (const auto& [name, node] : in_file_order(root)) {
    const std::size_t line = line_of(*node);
    if (node->is_table() || node->is_array_of_tables()) {
      const bool daemon = one_of(name, std::begin(kDaemonTables), std::end(kDaemonTables));
      if (!daemon && !one_of(name, std::begin(kOtherTables), std::end(kOtherTables))) {
        refuse(where, line,
               "unknown table [" + log_excerpt(name) +
                   "] (plant, controller, monitor, experiment, schedule)");
      }
      if (name == "schedule" ? !node->is_array_of_tables() : !node->is_table()) {
        refuse(where, line,
               name == "schedule"
                   ? std::string("schedule is an array of tables ([[schedule]])")
                   : "[" + std::string(name) + "] is one table, not an array of them");
      }
      continue;
    }
    add_flag(name, *node, where, out);
  }
  if (!section.empty()) {
    if (const toml::table* t = root[section].as_table()) {
      for (const auto& [name, node] : in_file_order(*t)) add_flag(name, *node, where, out);
    }
  }
  return out;
}

std::vector<ScheduleEntry> parse_schedule_text(std::string_view text, const std::string& where) {
  const toml::table root = parse(text, where);
  std::vector<ScheduleEntry> out;
  const toml::node_view<const toml::node> schedule = root["schedule"];
  if (!schedule) return out;
  const toml::array* entries = schedule.as_array();
  if (entries == nullptr || !entries->is_array_of_tables()) {
    refuse(where, line_of(*schedule.node()), "schedule is an array of tables ([[schedule]])");
  }
  for (const toml::node& n : *entries) {
    const toml::table& t = *n.as_table();
    const std::size_t line = line_of(n);
    if (out.size() >= kMaxScheduleEntries) {
      refuse(where, line, "more than " + std::to_string(kMaxScheduleEntries) + " requests");
    }
    ScheduleEntry e;
    e.line = line;
    for (const auto& [key, value] : t) {
      const std::string_view k = key.str();
      if (k == "step") {
        const auto* i = value.as_integer();
        if (i == nullptr || i->get() < 0)
          refuse(where, line_of(value), "step is a whole number >= 0");
        e.step = i->get();
      } else if (k == "name") {
        const auto* s = value.as_string();
        if (s == nullptr || s->get().empty() || s->get().size() > 31 ||
            s->get().find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_-") != std::string::npos) {
          refuse(where, line_of(value), "name is a parameter's name (1 to 31 of A-Z a-z 0-9 _ -)");
        }
        e.name = s->get();
      } else if (k == "value") {
        const auto number = [&](const toml::node& v) {
          if (const auto* i = v.as_integer()) return static_cast<double>(i->get());
          if (const auto* d = v.as_floating_point()) return d->get();
          refuse(where, line_of(v), "value is a number or a list of numbers");
        };
        if (const auto* a = value.as_array()) {
          if (a->size() > 16384) refuse(where, line_of(value), "more values than a matrix holds");
          for (const toml::node& v : *a) e.values.push_back(number(v));
        } else {
          e.values.push_back(number(value));
        }
      } else {
        refuse(where, line_of(value), "unknown key '" + log_excerpt(k) + "' (step, name, value)");
      }
    }
    if (e.name.empty() || e.values.empty())
      refuse(where, line, "a request needs a name and a value");
    out.push_back(std::move(e));
  }
  return out;
}

std::string experiment_value(std::string_view text, const std::string& where,
                             std::string_view key) {
  const toml::table root = parse(text, where);
  const toml::node* n = root["experiment"][key].node();
  if (n == nullptr) return "";
  if (const auto* a = n->as_array()) {
    std::string joined;
    for (const toml::node& v : *a) {
      if (!joined.empty()) joined += ' ';
      joined += scalar_text(v, where, std::string(key));
    }
    return joined;
  }
  return scalar_text(*n, where, std::string(key));
}

std::vector<std::string> with_config_file(int argc, const char* const* argv,
                                          const std::function<bool(const std::string&)>& known,
                                          std::string_view section) {
  std::vector<std::string> args(argv, argv + argc);
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "--config" && i + 1 < argc) path = argv[i + 1];
    if (a.rfind("--config=", 0) == 0) path = a.substr(9);
  }
  if (path.empty()) return args;
  std::vector<std::string> out = {args.front()};
  for (const auto& e : parse_config_text(read_file(path, kMaxConfigBytes), path, section)) {
    if (e.name == "help" || e.name == "version") {
      throw std::runtime_error(path + " line " + std::to_string(e.line) + ": '" + e.name +
                               "' is not a setting");
    }
    // The command line's --config would win, so such a line would silently do nothing.
    if (e.name == "config") {
      throw std::runtime_error(path + " line " + std::to_string(e.line) +
                               ": a config file cannot name another (config = " + e.value + ")");
    }
    if (known && !known(e.name)) {
      throw std::runtime_error(path + " line " + std::to_string(e.line) + ": unknown key '" +
                               e.name + "' (no flag --" + e.name + ")");
    }
    out.push_back("--" + e.name + "=" + e.value);
  }
  out.insert(out.end(), args.begin() + 1, args.end());
  return out;
}

}  // namespace hk::common
