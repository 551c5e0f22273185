// The one exception type for bad caller input (a missing file, a malformed
// recording, a negative length, inverted bounds). Caught once at the public
// entry; library code never prints. Expected numerical outcomes are values,
// not exceptions (docs/errors.md).
#pragma once

#include <stdexcept>
#include <string>

namespace bipedgen {

// What went wrong, where (file, line, column or element), what was expected,
// what was found, and a hint for fixing it. what() joins them into one message:
//   "<where>: <what>: expected <expected>, got <got> (hint: <hint>)"
// with control characters and bytes that are not UTF-8 shown as \xHH
// (model/input_text.h); parts() keeps them as given.
class InputError : public std::runtime_error {
 public:
  struct Parts {
    std::string what;
    std::string where;
    std::string expected;
    std::string got;
    std::string hint;
  };

  explicit InputError(Parts parts);

  const Parts& parts() const noexcept { return parts_; }

 private:
  static std::string Format(const Parts& p);
  Parts parts_;
};

}  // namespace bipedgen
