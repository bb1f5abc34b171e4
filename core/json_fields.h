// Strict readers of JSON fields for the project's file formats (plant.json,
// cuts.json, camera.json), and the JSON form of a point.
#pragma once

#include <cstdint>
#include <string>

#include "core/file_io.h"
#include "core/geometry.h"

namespace pb {

// Strict field readers shared by the file parsers. Each
// throws InputError "<where>: missing field 'key'" or "<where>: field 'key'
// must be ..." so that a malformed file is reported with the field it lacks.
const Json& JsonField(const Json& j, const char* key, const std::string& where);
double JsonNumber(const Json& j, const char* key, const std::string& where);  // finite
int64_t JsonInt(const Json& j, const char* key, const std::string& where);
std::string JsonString(const Json& j, const char* key, const std::string& where);
bool JsonBool(const Json& j, const char* key, const std::string& where);
Vec3 JsonVec3(const Json& j, const char* key, const std::string& where);
Json Vec3ToJson(const Vec3& v);

// "<where>: ", or "" for an empty `where`: the start of such messages.
std::string WherePrefix(const std::string& where);

}  // namespace pb
