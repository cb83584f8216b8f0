#include "sonar/core/error.hpp"

namespace sonar::core {

namespace {
std::string compose(const std::string& source, const std::string& field, const std::string& what) {
  std::string message = source;
  if (!field.empty()) message += ": " + field;
  return message + ": " + what;
}
}  // namespace

InputError::InputError(const std::string& source, const std::string& field, const std::string& what)
    : std::runtime_error(compose(source, field, what)) {}

}  // namespace sonar::core
