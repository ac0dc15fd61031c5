// Error values for parsers that must never throw through a device loop.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace sketch::hid {

struct ParseError {
  std::size_t position = 0;  // a line number (traces) or byte offset (descriptors, reports)
  std::string reason;
};

// A value or the error that prevented it (std::expected is C++23).
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(ParseError error) : error_(std::move(error)) {}  // NOLINT
  explicit operator bool() const { return value_.has_value(); }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  const ParseError& error() const { return error_; }

 private:
  std::optional<T> value_;
  ParseError error_;
};

}  // namespace sketch::hid
