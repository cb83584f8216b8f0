#pragma once

#include <stdexcept>
#include <string>

namespace sonar::core {

/// `text` with line breaks and control characters (not tab) written as escapes ("\n",
/// "\x01"), so that a message quoting bad input (a parser's error with the offending byte)
/// stays on one line.
std::string oneLine(const std::string& text);

/// Bad user input (a file, a field, a flag): the message names where, e.g.
/// "house.json: objects[3].size: expected 3 positive numbers". The CLI prints it
/// on one line and exits with status 2; the message is always one line (oneLine).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(oneLine(message)) {}
  /// Builds "<source>: <field>: <what>" (the field part omitted when empty).
  InputError(const std::string& source, const std::string& field, const std::string& what);
};

}  // namespace sonar::core
