#pragma once

#include <stdexcept>
#include <string>

namespace sonar::core {

/// Bad user input (a file, a field, a flag): the message names where, e.g.
/// "house.json: objects[3].size: expected 3 positive numbers". The CLI prints it
/// on one line and exits with status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  /// Builds "<source>: <field>: <what>" (the field part omitted when empty).
  InputError(const std::string& source, const std::string& field, const std::string& what);
};

}  // namespace sonar::core
