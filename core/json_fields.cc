#include "core/json_fields.h"

#include <cmath>

#include "core/error.h"

namespace pb {

std::string WherePrefix(const std::string& where) { return where.empty() ? "" : where + ": "; }

const Json& JsonField(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object()) throw InputError(WherePrefix(where) + "expected an object with field '" + key + "'");
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(WherePrefix(where) + "missing field '" + key + "'");
  return *it;
}

double JsonNumber(const Json& j, const char* key, const std::string& where) {
  const Json& v = JsonField(j, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw InputError(WherePrefix(where) + "field '" + key + "' must be a finite number, got " + v.dump());
  return v.get<double>();
}

int64_t JsonInt(const Json& j, const char* key, const std::string& where) {
  const Json& v = JsonField(j, key, where);
  if (!v.is_number_integer())
    throw InputError(WherePrefix(where) + "field '" + key + "' must be an integer, got " + v.dump());
  return v.get<int64_t>();
}

std::string JsonString(const Json& j, const char* key, const std::string& where) {
  const Json& v = JsonField(j, key, where);
  if (!v.is_string())
    throw InputError(WherePrefix(where) + "field '" + key + "' must be a string, got " + v.dump());
  return v.get<std::string>();
}

bool JsonBool(const Json& j, const char* key, const std::string& where) {
  const Json& v = JsonField(j, key, where);
  if (!v.is_boolean())
    throw InputError(WherePrefix(where) + "field '" + key + "' must be true or false, got " + v.dump());
  return v.get<bool>();
}

Vec3 JsonVec3(const Json& j, const char* key, const std::string& where) {
  const Json& v = JsonField(j, key, where);
  bool ok = v.is_array() && v.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) ok = v[i].is_number() && std::isfinite(v[i].get<double>());
  if (!ok)
    throw InputError(WherePrefix(where) + "field '" + key + "' must be [x, y, z] (3 finite numbers), got " +
                     v.dump());
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

Json Vec3ToJson(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace pb
