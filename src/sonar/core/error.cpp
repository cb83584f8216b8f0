#include "sonar/core/error.hpp"

namespace sonar::core {

std::string oneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if ((c < 0x20 && c != '\t') || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

namespace {
std::string compose(const std::string& source, const std::string& field, const std::string& what) {
  std::string message = source;
  if (!field.empty()) message += ": " + field;
  return message + ": " + what;
}
}  // namespace

InputError::InputError(const std::string& source, const std::string& field, const std::string& what)
    : std::runtime_error(oneLine(compose(source, field, what))) {}

}  // namespace sonar::core
