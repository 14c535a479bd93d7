// SPDX-License-Identifier: Apache-2.0
#pragma once
// Number checks for CLI11 flags (and so for --config files, which become flags) that refuse NaN
// and infinities. CLI11's own Range, PositiveNumber and NonNegativeNumber only compare, and NaN
// fails no comparison, so "nan" (or "1e999") passed them: a NaN period made a loop's deadline
// lie in the past for good, a NaN bound switched its check off. Header-only, for the programs and
// the flag definitions of the nodes (which link CLI11); hk_common itself does not.

#include <cmath>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace hk::common {

namespace detail {
// "" for text that is not a number of strtod's (CLI11's conversion then says what it is) or a
// finite one; else why not.
inline std::string non_finite(const std::string& text) {
  if (text.empty()) return "";
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return "";
  if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
  return "";
}

inline CLI::Validator finite_and(const CLI::Validator& check) {
  return CLI::Validator(
      [check](std::string& text) {
        const std::string why = non_finite(text);
        return why.empty() ? check(text) : why;
      },
      check.get_description());
}
}  // namespace detail

// A finite number within [min, max] (CLI::Range's check and help text).
template <typename T>
CLI::Validator FiniteRange(T min, T max) {
  return detail::finite_and(CLI::Range(min, max));
}

// A finite number > 0, and one >= 0.
inline CLI::Validator FinitePositive() { return detail::finite_and(CLI::PositiveNumber); }
inline CLI::Validator FiniteNonNegative() { return detail::finite_and(CLI::NonNegativeNumber); }

}  // namespace hk::common
