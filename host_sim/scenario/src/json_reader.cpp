#include "json_reader.hpp"

#include <limits>

namespace mu::sim::scenario_json {

namespace {

std::string join_names(const std::vector<Unit>& units) {
  std::string text;
  for (const Unit& unit : units) {
    text += text.empty() ? "" : ", ";
    text += unit.name;
  }
  return text;
}

std::string join_keys(const std::set<std::string>& keys) {
  std::string text;
  for (const std::string& key : keys) {
    text += text.empty() ? "" : ", ";
    text += key;
  }
  return text;
}

}  // namespace

const std::vector<Unit>& units_of(Quantity quantity) {
  constexpr double kDegToRad = 0.017453292519943295769236907684886;
  static const std::vector<Unit> kTime = {{"s", 1.0}, {"ms", 1e-3}, {"min", 60.0}};
  static const std::vector<Unit> kDistance = {{"m", 1.0}, {"km", 1000.0}};
  static const std::vector<Unit> kSpeed = {{"km/h", 1.0 / 3.6}, {"m/s", 1.0}};
  static const std::vector<Unit> kAcceleration = {{"m/s^2", 1.0}, {"g", 9.80665}};
  static const std::vector<Unit> kAngle = {{"deg", kDegToRad}, {"rad", 1.0}};
  static const std::vector<Unit> kAngularRate = {{"deg/s", kDegToRad}, {"rad/s", 1.0}};
  static const std::vector<Unit> kTorque = {{"Nm", 1.0}};
  static const std::vector<Unit> kFrequency = {{"Hz", 1.0}};
  static const std::vector<Unit> kFraction = {{"%", 0.01}, {"-", 1.0}};
  switch (quantity) {
    case Quantity::kTime:
      return kTime;
    case Quantity::kDistance:
      return kDistance;
    case Quantity::kSpeed:
      return kSpeed;
    case Quantity::kAcceleration:
      return kAcceleration;
    case Quantity::kAngle:
      return kAngle;
    case Quantity::kAngularRate:
      return kAngularRate;
    case Quantity::kTorque:
      return kTorque;
    case Quantity::kFrequency:
      return kFrequency;
    case Quantity::kFraction:
      break;
  }
  return kFraction;
}

void Context::fail(const std::string& path, const std::string& problem) const {
  throw ScenarioError(file_name_ + ": " + (path.empty() ? std::string("(top level)") : path) + ": " +
                      problem);
}

std::string type_name(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "a number";
    case nlohmann::json::value_t::binary:
    case nlohmann::json::value_t::discarded:
      break;
  }
  return "an unsupported value";
}

ObjectReader::ObjectReader(const Context& context, const nlohmann::json& value, std::string path)
    : context_(context), value_(value), path_(std::move(path)) {
  if (!value_.is_object()) {
    context_.fail(path_, "expected an object, got " + type_name(value_));
  }
}

std::string ObjectReader::path_of(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

void ObjectReader::fail(const char* key, const std::string& problem) const {
  context_.fail(path_of(key), problem);
}

bool ObjectReader::has(const char* key) {
  known_.insert(key);
  return value_.contains(key);
}

const nlohmann::json& ObjectReader::field(const char* key) {
  known_.insert(key);
  const auto found = value_.find(key);
  if (found == value_.end()) {
    fail(key, "missing field");
  }
  return *found;
}

double ObjectReader::number(const char* key) {
  const nlohmann::json& value = field(key);
  if (!value.is_number()) {
    fail(key, "expected a number, got " + type_name(value));
  }
  return value.get<double>();
}

std::int64_t ObjectReader::integer(const char* key) {
  const nlohmann::json& value = field(key);
  if (!value.is_number_integer()) {
    fail(key,
         "expected an integer, got " + (value.is_number() ? std::string("a fraction") : type_name(value)));
  }
  if (value.is_number_unsigned() &&
      value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    fail(key, "integer too large");
  }
  return value.get<std::int64_t>();
}

bool ObjectReader::boolean(const char* key) {
  const nlohmann::json& value = field(key);
  if (!value.is_boolean()) {
    fail(key, "expected true or false, got " + type_name(value));
  }
  return value.get<bool>();
}

std::string ObjectReader::string(const char* key) {
  const nlohmann::json& value = field(key);
  if (!value.is_string()) {
    fail(key, "expected a string, got " + type_name(value));
  }
  return value.get<std::string>();
}

std::string ObjectReader::choice(const char* key, std::initializer_list<const char*> choices) {
  const std::string value = string(key);
  std::string listed;
  for (const char* candidate : choices) {
    if (value == candidate) {
      return value;
    }
    listed += listed.empty() ? "" : ", ";
    listed += candidate;
  }
  fail(key, "\"" + value + "\" is not one of " + listed);
}

namespace {

double unit_factor(const ObjectReader& reader, const char* key, const std::string& unit, Quantity quantity) {
  for (const Unit& candidate : units_of(quantity)) {
    if (unit == candidate.name) {
      return candidate.to_si;
    }
  }
  reader.fail(key, "unit \"" + unit + "\" is not one of " + join_names(units_of(quantity)));
}

}  // namespace

double ObjectReader::quantity(const char* key, Quantity quantity) {
  ObjectReader wrapped = object(key);
  const double value = wrapped.number("value");
  const std::string unit = wrapped.string("unit");
  wrapped.finish();
  return value * unit_factor(*this, key, unit, quantity);
}

std::vector<double> ObjectReader::quantity_list(const char* key, Quantity quantity) {
  ObjectReader wrapped = object(key);
  ArrayReader values = wrapped.array("value");
  const std::string unit = wrapped.string("unit");
  wrapped.finish();
  const double factor = unit_factor(*this, key, unit, quantity);
  std::vector<double> result;
  for (std::size_t i = 0; i < values.size(); ++i) {
    result.push_back(values.number(i) * factor);
  }
  return result;
}

ObjectReader ObjectReader::object(const char* key) {
  const nlohmann::json& value = field(key);
  if (!value.is_object()) {
    fail(key, "expected an object, got " + type_name(value));
  }
  return ObjectReader(context_, value, path_of(key));
}

ArrayReader ObjectReader::array(const char* key) {
  const nlohmann::json& value = field(key);
  if (!value.is_array()) {
    fail(key, "expected an array, got " + type_name(value));
  }
  return ArrayReader(context_, value, path_of(key));
}

void ObjectReader::finish() const {
  for (auto item = value_.begin(); item != value_.end(); ++item) {
    if (known_.count(item.key()) == 0U) {
      context_.fail(path_of(item.key().c_str()), "unknown field (known here: " + join_keys(known_) + ")");
    }
  }
}

ArrayReader::ArrayReader(const Context& context, const nlohmann::json& value, std::string path)
    : context_(context), value_(value), path_(std::move(path)) {}

std::string ArrayReader::path_of(std::size_t index) const {
  return path_ + "[" + std::to_string(index) + "]";
}

void ArrayReader::fail(std::size_t index, const std::string& problem) const {
  context_.fail(path_of(index), problem);
}

ObjectReader ArrayReader::object(std::size_t index) const {
  return ObjectReader(context_, value_.at(index), path_of(index));
}

std::string ArrayReader::string(std::size_t index) const {
  const nlohmann::json& value = value_.at(index);
  if (!value.is_string()) {
    fail(index, "expected a string, got " + type_name(value));
  }
  return value.get<std::string>();
}

double ArrayReader::number(std::size_t index) const {
  const nlohmann::json& value = value_.at(index);
  if (!value.is_number()) {
    fail(index, "expected a number, got " + type_name(value));
  }
  return value.get<double>();
}

}  // namespace mu::sim::scenario_json
