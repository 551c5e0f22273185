#include <bipedgen/runtime/gait_text.h>

#include <bipedgen/model/input_text.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

namespace bipedgen::runtime::gait_text {

bool IsBlank(std::string_view s) { return Trim(s).empty(); }

std::string ToLower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) { return ToLower(a) == ToLower(b); }

// Escaped (control characters and bytes that are not UTF-8 as \xHH) and shortened.
std::string Quote(std::string_view s) { return QuoteForMessage(s, kMaxGotChars); }

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    auto line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

// OpenSim writes tabs, often padded with spaces; hand-made files use spaces.
std::vector<std::string_view> SplitWhitespace(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i == line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// from_chars takes "nan" and "inf" as numbers, so they are caught afterwards
// with their own status.
NumberStatus ParseNumber(std::string_view field, double& value) {
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  // from_chars refuses a leading '+', which some exporters write.
  if (field.size() > 1 && field[0] == '+' && field[1] != '-' && field[1] != '+') ++begin;
  if (begin == end) return NumberStatus::kNotNumber;
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return NumberStatus::kNotNumber;
  if (!std::isfinite(value)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

}  // namespace bipedgen::runtime::gait_text
