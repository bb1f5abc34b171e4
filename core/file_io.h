// File IO at the boundary: atomic writes, JSON reading with clear errors.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace pb {

using Json = nlohmann::ordered_json;

// Reads a whole file; InputError naming the file when it cannot be read.
std::string ReadTextFile(const std::filesystem::path& path);
// Writes `content` to a temporary file beside `path`, then renames it over
// `path`, so a reader never sees a half-written file.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);
// Parses JSON; InputError "FILE: not valid JSON: ..." on failure.
Json ReadJsonFile(const std::filesystem::path& path);
Json ParseJson(const std::string& text, const std::string& where);
// Pretty JSON with a trailing newline; doubles printed round-trip exactly,
// so the same values give the same bytes.
std::string DumpJson(const Json& j);

}  // namespace pb
