// SPDX-License-Identifier: Apache-2.0
#include "hk/common/config_file.hpp"

#include <stdexcept>

#include "hk/common/atomic_file.hpp"
#include "hk/common/robot_name.hpp"

namespace hk::common {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool name_char(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-'; }

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '+' || c == '-' || c == '/' || c == ':';
}

}  // namespace

std::vector<ConfigEntry> parse_config_text(std::string_view text, const std::string& where) {
  if (text.size() > kMaxConfigBytes) {
    throw std::runtime_error(where + ": larger than " + std::to_string(kMaxConfigBytes) + " bytes");
  }
  std::vector<ConfigEntry> entries;
  std::size_t line = 0;
  while (!text.empty()) {
    ++line;
    const std::size_t end = text.find('\n');
    const std::string_view raw = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    const std::string_view content = trim(raw);
    const auto bad = [&](const std::string& why) {
      return std::runtime_error(where + " line " + std::to_string(line) + ": " + why + " ('" +
                                log_excerpt(content) + "')");
    };
    if (content.empty() || content.front() == '#' || content.front() == ';') continue;
    const std::size_t eq = content.find('=');
    if (eq == std::string_view::npos) throw bad("expected name = value");
    std::string name(trim(content.substr(0, eq)));
    const std::string_view value = trim(content.substr(eq + 1));
    for (char& c : name) {
      if (c == '_') c = '-';
    }
    if (name.empty() || name.size() > 40) throw bad("a flag name of 1 to 40 characters");
    for (char c : name) {
      if (!name_char(c)) throw bad("a flag name is lower-case letters, digits and -");
    }
    std::string v;
    if (!value.empty() && value.front() == '"') {
      if (value.size() < 2 || value.back() != '"') throw bad("an unterminated quoted value");
      const std::string_view inner = value.substr(1, value.size() - 2);
      for (char c : inner) {
        if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) {
          throw bad("a quoted value without quotes, backslashes or control characters");
        }
      }
      v = std::string(inner);
    } else {
      if (value.empty()) throw bad("a value after '='");
      for (char c : value) {
        if (!word_char(c)) throw bad("a value is a word of A-Z a-z 0-9 _ . + - / : or \"quoted\"");
      }
      v = std::string(value);
    }
    if (entries.size() == kMaxConfigEntries) {
      throw bad("more than " + std::to_string(kMaxConfigEntries) + " flags");
    }
    entries.push_back(ConfigEntry{std::move(name), std::move(v), line});
  }
  return entries;
}

std::vector<std::string> with_config_file(int argc, const char* const* argv,
                                          const std::function<bool(const std::string&)>& known) {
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
  for (const auto& e : parse_config_text(read_file(path, kMaxConfigBytes), path)) {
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
