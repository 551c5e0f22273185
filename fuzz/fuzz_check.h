// What every fuzz target requires of a reader: it returns a value that keeps
// the reader's promises, or throws bipedgen::InputError with a message that
// starts with the input's name. Anything else (another exception, a crash, a
// sanitizer report, a hang, a leak) is a finding.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <initializer_list>
#include <string>
#include <string_view>
#include <typeinfo>

#include <bipedgen/model/input_error.h>

namespace bipedgen::fuzz {

// Reports a broken promise and aborts, which libFuzzer records as a crash
// with the input that caused it.
[[noreturn]] inline void Fail(std::string_view what, std::string_view detail = {}) {
  std::fprintf(stderr, "fuzz finding: %.*s%s%.*s\n", static_cast<int>(what.size()), what.data(),
               detail.empty() ? "" : ": ", static_cast<int>(detail.size()), detail.data());
  std::abort();
}

inline void Require(bool ok, std::string_view what) {
  if (!ok) Fail(what);
}

// Runs read(input). An InputError is the expected way to reject the input;
// its message must say what went wrong and where (one of `sources`).
template <class Read>
void ExpectValueOrInputError(Read&& read, std::initializer_list<std::string_view> sources) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string_view message = e.what();
    Require(!e.parts().what.empty() && !message.empty(), "InputError without a message");
    bool names_source = false;
    for (std::string_view s : sources) names_source = names_source || message.starts_with(s);
    if (!names_source) Fail("InputError that does not start with the input's name", message);
  } catch (const std::exception& e) {
    Fail(std::string("exception other than InputError: ") + typeid(e).name(), e.what());
  } catch (...) {
    Fail("exception that is not a std::exception");
  }
}

}  // namespace bipedgen::fuzz
