// Text helpers the gait readers share (runtime/gait_io.cc, runtime/bvh_reader.cc,
// runtime/bvh_map.cc): splitting lines and fields, strict numbers, and quoting
// offending text in messages. Internal to runtime/; not part of its interface.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/model/input_text.h>

namespace bipedgen::runtime::gait_text {

// Offending text is quoted in messages; a whole corrupt line would drown them.
inline constexpr std::size_t kMaxGotChars = 40;

using bipedgen::Trim;  // model/input_text.h
bool IsBlank(std::string_view s);
std::string ToLower(std::string_view s);
bool EqualsIgnoringCase(std::string_view a, std::string_view b);

// "text", escaped and shortened (model/input_text.h).
std::string Quote(std::string_view s);

// Lines without their terminators; "\r\n" and "\n" both end a line (mixed in
// one file too), and a final terminator does not start another (empty) line.
std::vector<std::string_view> SplitLines(std::string_view text);

// Fields separated by any run of spaces and tabs.
std::vector<std::string_view> SplitWhitespace(std::string_view line);

enum class NumberStatus { kOk, kNotNumber, kNotFinite, kOutOfRange };

// Strict: the whole field is one decimal number (std::from_chars, a leading '+'
// allowed); NaN and infinities are kNotFinite, beyond a double kOutOfRange.
NumberStatus ParseNumber(std::string_view field, double& value);

}  // namespace bipedgen::runtime::gait_text
