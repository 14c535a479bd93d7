// SPDX-License-Identifier: Apache-2.0
#pragma once
// Text of at most N - 1 characters in a buffer of its own: what the real-time thread builds and
// hands over (reasons, names, log lines) without touching the heap. Longer text is cut at N - 1
// characters; format() is printf-style.

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace hk::common {

template <std::size_t N>
class FixedText {
 public:
  static_assert(N > 1);
  FixedText() = default;
  FixedText(std::string_view text) { assign(text); }  // NOLINT: implicit, as a string is
  FixedText(const char* text) { assign(text); }       // NOLINT

  FixedText& operator=(std::string_view text) {
    assign(text);
    return *this;
  }
  FixedText& operator=(const char* text) {
    assign(text);
    return *this;
  }

  void assign(std::string_view text) {
    size_ = text.size() < N - 1 ? text.size() : N - 1;
    std::memcpy(data_, text.data(), size_);
    data_[size_] = '\0';
  }
  // Replaces the text with printf-formatted text.
  void format(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    va_list args;
    va_start(args, fmt);
    const int written = std::vsnprintf(data_, N, fmt, args);
    va_end(args);
    size_ = written < 0 ? 0 : (static_cast<std::size_t>(written) < N ? written : N - 1);
    data_[size_] = '\0';
  }
  void clear() {
    size_ = 0;
    data_[0] = '\0';
  }

  const char* c_str() const { return data_; }
  std::string_view view() const { return {data_, size_}; }
  operator std::string_view() const { return view(); }  // NOLINT
  std::string str() const { return std::string(data_, size_); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  static constexpr std::size_t capacity() { return N - 1; }

  friend bool operator==(const FixedText& a, std::string_view b) { return a.view() == b; }
  friend bool operator==(std::string_view a, const FixedText& b) { return a == b.view(); }
  friend bool operator!=(const FixedText& a, std::string_view b) { return a.view() != b; }

 private:
  char data_[N] = {};
  std::size_t size_ = 0;
};

}  // namespace hk::common
