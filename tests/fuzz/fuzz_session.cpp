// Any text as a session file (JSON Lines): read, or refused with the readers' own error
// (sketch::InputError naming the file, one line) — never a crash, never another
// exception (a library's internal one would reach the user as a message they cannot act
// on); what reads is written again and reads back with the same strokes and samples.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sketch/errors.hpp"
#include "sketch/session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  sketch::Session s;
  try {
    s = sketch::read_session(in, "fuzz");
  } catch (const sketch::InputError& e) {
    // A clear error is the right answer to most inputs: it names the file, on one line.
    const std::string what = e.what();
    if (e.file() != "fuzz" || e.reason().empty() || what.find('\n') != std::string::npos) __builtin_trap();
    return 0;
  }
  std::ostringstream out;
  sketch::write_session(out, s);
  std::istringstream again(out.str());
  sketch::Session back = sketch::read_session(again, "again");  // throws (and fails) if we wrote what we cannot read
  if (back.strokes.size() != s.strokes.size()) __builtin_trap();
  for (std::size_t k = 0; k < s.strokes.size(); ++k)
    if (back.strokes[k].samples.size() != s.strokes[k].samples.size()) __builtin_trap();
  return 0;
}
