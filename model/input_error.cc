#include <bipedgen/model/input_error.h>

#include <utility>

#include <bipedgen/model/input_text.h>

namespace bipedgen {

InputError::InputError(Parts parts) : std::runtime_error(Format(parts)), parts_(std::move(parts)) {}

std::string InputError::Format(const Parts& p) {
  std::string s;
  if (!p.where.empty()) s += p.where + ": ";
  s += p.what;
  if (!p.expected.empty()) s += ": expected " + p.expected;
  if (!p.got.empty()) s += (p.expected.empty() ? ": got " : ", got ") + p.got;
  if (!p.hint.empty()) s += " (hint: " + p.hint + ")";
  // The last guard against raw bytes from outside (a path, a library's
  // message) reaching the terminal: control characters and bytes that are not
  // UTF-8 as \xHH. Text the readers quote is escaped already.
  return EscapeForMessage(s);
}

}  // namespace bipedgen
