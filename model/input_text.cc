#include <bipedgen/model/input_text.h>

#include <fmt/format.h>

namespace bipedgen {

std::size_t Utf8LeadLength(unsigned char lead) noexcept {
  if (lead >= 0x01 && lead <= 0x7F) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) return 2;
  if (lead >= 0xE0 && lead <= 0xEF) return 3;
  if (lead >= 0xF0 && lead <= 0xF4) return 4;
  return 0;  // NUL, a continuation byte, or never in UTF-8
}

std::size_t Utf8CharLength(std::string_view text, std::size_t i) noexcept {
  if (i >= text.size()) return 0;
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const std::size_t n = Utf8LeadLength(lead);
  if (n == 0 || i + n > text.size()) return 0;
  // The range of the first continuation byte excludes overlong forms,
  // surrogates and code points beyond U+10FFFF.
  unsigned char low = 0x80, high = 0xBF;
  if (lead == 0xE0) low = 0xA0;
  if (lead == 0xED) high = 0x9F;
  if (lead == 0xF0) low = 0x90;
  if (lead == 0xF4) high = 0x8F;
  for (std::size_t k = 1; k < n; ++k) {
    const unsigned char c = byte(i + k);
    if (c < (k == 1 ? low : 0x80) || c > (k == 1 ? high : 0xBF)) return 0;
  }
  return n;
}

bool IsUtf8(std::string_view text) noexcept {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = Utf8CharLength(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string EscapeForMessage(std::string_view text, std::size_t max_bytes) {
  const bool cut = text.size() > max_bytes;
  // Room for the "..." within max_bytes, as the gait reader always shortened.
  const std::size_t budget = cut ? (max_bytes > 3 ? max_bytes - 3 : 0) : text.size();
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t n = Utf8CharLength(text, i);
    const std::size_t take = n == 0 ? 1 : n;
    if (i + take > budget) break;
    if (n == 1 && ((c >= 0x20 && c < 0x7F) || c == '\t')) {
      out += static_cast<char>(c);
    } else if (n > 1) {
      out.append(text.substr(i, n));
    } else {
      out += fmt::format("\\x{:02X}", c);
    }
    i += take;
  }
  if (cut) out += "...";
  return out;
}

// Built by appending: GCC 12's -Wrestrict misfires on "\"" + std::string at -O2.
std::string QuoteForMessage(std::string_view text, std::size_t max_bytes) {
  std::string out = "\"";
  out += EscapeForMessage(text, max_bytes);
  out += '"';
  return out;
}

std::string_view Trim(std::string_view s) noexcept {
  constexpr std::string_view kBlank = " \t\r\f\v";
  const auto first = s.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(kBlank);
  return s.substr(first, last - first + 1);
}

}  // namespace bipedgen
