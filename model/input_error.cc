#include "model/input_error.h"

#include <utility>

namespace bipedgen {

InputError::InputError(Parts parts) : std::runtime_error(Format(parts)), parts_(std::move(parts)) {}

std::string InputError::Format(const Parts& p) {
  std::string s;
  if (!p.where.empty()) s += p.where + ": ";
  s += p.what;
  if (!p.expected.empty()) s += ": expected " + p.expected;
  if (!p.got.empty()) s += (p.expected.empty() ? ": got " : ", got ") + p.got;
  if (!p.hint.empty()) s += " (hint: " + p.hint + ")";
  return s;
}

}  // namespace bipedgen
