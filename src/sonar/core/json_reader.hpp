#pragma once

#include <initializer_list>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace sonar::core {

/// Points read from files lie within this many metres of the origin on every axis, and lengths
/// are at most twice that. Houses span tens of metres (MP3D's and ProcTHOR's too); the bound keeps
/// the grids laid over a house in memory and their cell indices in an int.
inline constexpr double kMaxCoordinateM = 200.0;

/// The value when it is a JSON integer within [lo, hi], else nullopt: a float (whole or not) or
/// an integer outside the range, which converting to the caller's type would cut to another value
/// or, from a float, make undefined.
std::optional<long long> integerIn(const nlohmann::json& value, long long lo, long long hi);

/// Read-only view of one JSON value that knows where it sits ("objects[3].size") and
/// in which file, so every validation failure throws an InputError naming both:
/// "house.json: objects[3].size: expected 3 positive numbers".
class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string source, std::string path = "");

  /// Member of an object; throws "missing field" when absent.
  JsonReader field(const std::string& key) const;
  /// Member of an object when present.
  std::optional<JsonReader> optionalField(const std::string& key) const;
  /// Element of an array (caller checked the size).
  JsonReader at(std::size_t i) const;
  /// Size of an array with at least min_size elements.
  std::size_t arraySize(std::size_t min_size = 0) const;

  double number() const;
  double positiveNumber() const;
  double nonNegativeNumber() const;
  int integer() const;
  bool boolean() const;
  std::string string() const;
  Eigen::Vector2d vec2() const;
  /// One coordinate of a point of the world: a number within kMaxCoordinateM of 0.
  double coordinate() const;
  /// A point of the world: 2 or 3 numbers, each within kMaxCoordinateM of 0.
  Eigen::Vector2d point2() const;
  Eigen::Vector3d point3() const;
  /// A size: a positive number, or 3, each at most 2 kMaxCoordinateM.
  double length() const;
  Eigen::Vector3d lengths3() const;

  /// Rejects keys of an object that are not in `allowed`.
  void rejectUnknownKeys(std::initializer_list<const char*> allowed) const;
  void requireObject() const;

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }
  const nlohmann::json& value() const { return *value_; }

 private:
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

/// Parses JSON text read from `path`; throws InputError naming the file on a syntax error or
/// a number too large for a double (nlohmann throws out_of_range for that, not parse_error).
nlohmann::json parseJsonText(const std::string& text, const std::string& path);

/// Parses a JSON file; throws InputError naming the file on I/O or syntax errors.
nlohmann::json readJsonFile(const std::string& path);

/// Writes text to a file atomically (temporary file in the same folder, then rename), so an
/// interrupted write never leaves a half-written file. Throws InputError on failure.
void writeFileAtomic(const std::string& path, const std::string& contents);

}  // namespace sonar::core
