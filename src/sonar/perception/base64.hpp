#pragma once

#include <optional>
#include <string>

namespace sonar::perception {

/// Standard base64 (RFC 4648, '+' and '/', '=' padding) of arbitrary bytes.
std::string base64Encode(const std::string& bytes);

/// Decodes standard base64; nullopt for any character outside the alphabet, bad padding or a
/// length that is not a multiple of 4. Never throws.
std::optional<std::string> base64Decode(const std::string& text);

}  // namespace sonar::perception
