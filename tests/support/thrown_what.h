// The message of the InputError a call throws, for tests that check what it says.
#pragma once

#include <functional>
#include <string>

#include <bipedgen/model/input_error.h>

namespace bipedgen::test_support {

// InputError's what(), or "(nothing thrown)"; any other exception propagates.
inline std::string ThrownWhat(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace bipedgen::test_support
