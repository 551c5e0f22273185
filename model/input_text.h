// Text from outside (file contents, paths, option values) as it may appear in
// messages: UTF-8 checked, and quoted with every byte that is not printable or
// not UTF-8 shown escaped, so no message echoes raw invalid bytes or control
// characters to the terminal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace bipedgen {

// The length (1 to 4) of the UTF-8 character at text[i], or 0 when the bytes
// there are not one: a continuation byte, an overlong form, a surrogate, a code
// point beyond U+10FFFF, a character cut off by the end of the text, or NUL.
std::size_t Utf8CharLength(std::string_view text, std::size_t i) noexcept;

// The length a character starting with this byte announces (1 to 4), or 0 for
// a byte that never starts one (NUL included).
std::size_t Utf8LeadLength(unsigned char lead) noexcept;

// Whether the whole text is UTF-8 without NUL bytes.
bool IsUtf8(std::string_view text) noexcept;

// The text with printable ASCII, tabs and valid non-ASCII UTF-8 characters
// kept, and every other byte (control characters, DEL, bytes that are not UTF-8) as
// \xHH; cut to about max_bytes of the original text, "..." marking the cut
// (never inside a character or an escape).
std::string EscapeForMessage(std::string_view text, std::size_t max_bytes = std::string_view::npos);

// The text without its leading and trailing blanks (space, \t, \r, \f, \v).
std::string_view Trim(std::string_view s) noexcept;

// EscapeForMessage in double quotes, shortened to 40 bytes of the text: how
// offending text is quoted in messages.
constexpr std::size_t kMaxQuotedBytes = 40;
std::string QuoteForMessage(std::string_view text, std::size_t max_bytes = kMaxQuotedBytes);

}  // namespace bipedgen
