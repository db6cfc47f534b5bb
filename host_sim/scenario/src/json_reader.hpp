#pragma once
// Strict reading of a scenario file's JSON: every value is looked up through a reader that knows its path,
// so that an unknown field, a missing field, a wrong type or a wrong unit fails with the file name and the
// JSON path ("straight_braking.json: driver.initial_speed: unit "kph" is not one of km/h, m/s").

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenario/scenario.hpp"

namespace mu::sim::scenario_json {

// Physical quantities the files may carry, each with its accepted units and their factors to SI.
enum class Quantity {
  kTime,
  kDistance,
  kSpeed,
  kAcceleration,
  kAngle,
  kAngularRate,
  kTorque,
  kFrequency,
  kFraction,  // "%" or "-"
};

struct Unit {
  const char* name;
  double to_si;
};

const std::vector<Unit>& units_of(Quantity quantity);

class Context {
 public:
  explicit Context(std::string file_name) : file_name_(std::move(file_name)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;

 private:
  std::string file_name_;
};

std::string type_name(const nlohmann::json& value);

class ArrayReader;

// One JSON object. Fields are taken by name; finish() rejects every field that was never asked for.
class ObjectReader {
 public:
  ObjectReader(const Context& context, const nlohmann::json& value, std::string path);

  // Whether an optional field is present; either way the key counts as known to finish().
  bool has(const char* key);

  double number(const char* key);
  std::int64_t integer(const char* key);
  bool boolean(const char* key);
  std::string string(const char* key);
  // One of `choices`, with the choice list in the error.
  std::string choice(const char* key, std::initializer_list<const char*> choices);
  // {"value": <number>, "unit": "<unit>"}, converted to SI.
  double quantity(const char* key, Quantity quantity);
  // {"value": [<number>, ...], "unit": "<unit>"}, converted to SI.
  std::vector<double> quantity_list(const char* key, Quantity quantity);
  ObjectReader object(const char* key);
  ArrayReader array(const char* key);

  // Rejects fields that were neither read nor asked about with has().
  void finish() const;

  std::string path_of(const char* key) const;
  [[noreturn]] void fail(const char* key, const std::string& problem) const;

 private:
  const nlohmann::json& field(const char* key);
  const nlohmann::json& typed_field(const char* key, nlohmann::json::value_t type, const char* type_label);

  const Context& context_;
  const nlohmann::json& value_;
  std::string path_;
  std::set<std::string> known_;
};

class ArrayReader {
 public:
  ArrayReader(const Context& context, const nlohmann::json& value, std::string path);

  std::size_t size() const { return value_.size(); }
  ObjectReader object(std::size_t index) const;
  std::string string(std::size_t index) const;
  double number(std::size_t index) const;
  std::string path_of(std::size_t index) const;
  [[noreturn]] void fail(std::size_t index, const std::string& problem) const;

 private:
  const Context& context_;
  const nlohmann::json& value_;
  std::string path_;
};

}  // namespace mu::sim::scenario_json
