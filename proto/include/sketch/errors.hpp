// The error vocabulary shared by every layer: bad input names its file and line, in one
// format, "file:line: reason" (or "file: reason" when no line is to blame).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace sketch {

// "file:line: reason", or "file: reason" when line is 0.
std::string located(std::string_view file, std::size_t line, std::string_view reason);

// Bad input in a file the user gave us (a session, a trace, an image, a settings file).
// `line` is 1-based, 0 when not tied to a line.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, const std::string& reason);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

}  // namespace sketch
