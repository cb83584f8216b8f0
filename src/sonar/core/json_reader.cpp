#include "sonar/core/json_reader.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "sonar/core/error.hpp"

namespace sonar::core {

JsonReader::JsonReader(const nlohmann::json& value, std::string source, std::string path)
    : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

void JsonReader::fail(const std::string& what) const { throw InputError(source_, path_, what); }

void JsonReader::requireObject() const {
  if (!value_->is_object()) fail("expected an object");
}

JsonReader JsonReader::field(const std::string& key) const {
  requireObject();
  const auto it = value_->find(key);
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (it == value_->end()) throw InputError(source_, child, "missing field");
  return JsonReader(*it, source_, child);
}

std::optional<JsonReader> JsonReader::optionalField(const std::string& key) const {
  requireObject();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonReader(*it, source_, path_.empty() ? key : path_ + "." + key);
}

JsonReader JsonReader::at(std::size_t i) const {
  return JsonReader((*value_)[i], source_, path_ + "[" + std::to_string(i) + "]");
}

std::size_t JsonReader::arraySize(std::size_t min_size) const {
  if (!value_->is_array()) fail("expected an array");
  if (value_->size() < min_size) {
    fail("expected an array of at least " + std::to_string(min_size) + " elements");
  }
  return value_->size();
}

double JsonReader::number() const {
  if (!value_->is_number()) fail("expected a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JsonReader::positiveNumber() const {
  if (!value_->is_number() || !(value_->get<double>() > 0.0) ||
      !std::isfinite(value_->get<double>())) {
    fail("expected a positive number");
  }
  return value_->get<double>();
}

double JsonReader::nonNegativeNumber() const {
  if (!value_->is_number() || !(value_->get<double>() >= 0.0) ||
      !std::isfinite(value_->get<double>())) {
    fail("expected a non-negative number");
  }
  return value_->get<double>();
}

std::optional<long long> integerIn(const nlohmann::json& value, long long lo, long long hi) {
  if (!value.is_number_integer()) return std::nullopt;
  // An unsigned above LLONG_MAX would read as a negative long long.
  if (value.is_number_unsigned() &&
      value.get<unsigned long long>() > static_cast<unsigned long long>(std::max(hi, 0LL)))
    return std::nullopt;
  const long long v = value.get<long long>();
  if (v < lo || v > hi) return std::nullopt;
  return v;
}

int JsonReader::integer() const {
  const auto v = integerIn(*value_, INT_MIN, INT_MAX);
  if (!v) fail("expected an integer");
  return static_cast<int>(*v);
}

bool JsonReader::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false");
  return value_->get<bool>();
}

std::string JsonReader::string() const {
  if (!value_->is_string()) fail("expected a string");
  return value_->get<std::string>();
}

namespace {
constexpr double kMaxLengthM = 2.0 * kMaxCoordinateM;

/// An array of n finite numbers in [lo, hi] (lo excluded when lo_open).
bool isNumberArrayIn(const nlohmann::json& v, std::size_t n, double lo, double hi, bool lo_open) {
  if (!v.is_array() || v.size() != n) return false;
  for (const auto& e : v) {
    if (!e.is_number()) return false;
    const double x = e.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (lo_open && x == lo)) return false;
  }
  return true;
}

std::string metres(double v) { return std::to_string(static_cast<int>(v)) + " m"; }
}  // namespace

Eigen::Vector2d JsonReader::vec2() const {
  if (!isNumberArrayIn(*value_, 2, -HUGE_VAL, HUGE_VAL, false)) fail("expected 2 numbers");
  return {(*value_)[0].get<double>(), (*value_)[1].get<double>()};
}

double JsonReader::coordinate() const {
  const double v = number();
  if (std::abs(v) > kMaxCoordinateM)
    fail("expected a coordinate within " + metres(kMaxCoordinateM) + " of the origin");
  return v;
}

Eigen::Vector2d JsonReader::point2() const {
  if (!isNumberArrayIn(*value_, 2, -kMaxCoordinateM, kMaxCoordinateM, false))
    fail("expected 2 numbers within " + metres(kMaxCoordinateM) + " of the origin");
  return {(*value_)[0].get<double>(), (*value_)[1].get<double>()};
}

Eigen::Vector3d JsonReader::point3() const {
  if (!isNumberArrayIn(*value_, 3, -kMaxCoordinateM, kMaxCoordinateM, false))
    fail("expected 3 numbers within " + metres(kMaxCoordinateM) + " of the origin");
  return {(*value_)[0].get<double>(), (*value_)[1].get<double>(), (*value_)[2].get<double>()};
}

double JsonReader::length() const {
  const double v = positiveNumber();
  if (v > kMaxLengthM) fail("expected a length of at most " + metres(kMaxLengthM));
  return v;
}

Eigen::Vector3d JsonReader::lengths3() const {
  if (!isNumberArrayIn(*value_, 3, 0.0, kMaxLengthM, true))
    fail("expected 3 positive numbers of at most " + metres(kMaxLengthM));
  return {(*value_)[0].get<double>(), (*value_)[1].get<double>(), (*value_)[2].get<double>()};
}

void JsonReader::rejectUnknownKeys(std::initializer_list<const char*> allowed) const {
  requireObject();
  for (const auto& item : value_->items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      throw InputError(source_, path_.empty() ? item.key() : path_ + "." + item.key(),
                       "unknown field");
    }
  }
}

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseJsonText(buffer.str(), path);
}

nlohmann::json parseJsonText(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", "invalid JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::out_of_range&) {
    throw InputError(path, "", "invalid JSON: a number is too large for a double");
  }
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "", "cannot write file");
    out << contents;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path, "", "write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path, "", "cannot replace file");
  }
}

}  // namespace sonar::core
