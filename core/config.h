// Strict YAML configuration for Params structs.
//
// A Params struct lists its fields once, in a Visit method:
//
//   struct FooParams {
//     double distance = 0.45;  // m
//     std::string mode = "arc";
//     template <class A> void Visit(A& a) {
//       a("distance", distance, "camera distance to the target (m)", Range{0.05, 3});
//       a("mode", mode, "path shape", Choices{"arc", "orbit"});
//     }
//     void Validate() const;  // optional: cross-field checks, throws InputError
//   };
//
// Loading starts from the defaults, so a file states only what differs. An
// unknown key is an error naming the closest valid key and the file and line;
// `key=value` overrides use dotted paths into the same tree; the resolved
// config is written back with the field comments.
#pragma once

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/file_io.h"

namespace pb {

struct Range {
  double min;
  double max;
};

struct Choices {
  std::vector<std::string> values;
  Choices(std::initializer_list<const char*> v) : values(v.begin(), v.end()) {}
  explicit Choices(std::vector<std::string> v) : values(std::move(v)) {}
};

template <class T, class A>
concept Visitable = requires(T& t, A& a) { t.Visit(a); };

template <class T>
concept Validatable = requires(const T& t) { t.Validate(); };

// A struct with named presets: `preset: NAME` sets many fields at once, and
// the other keys of the same block then override single fields. ApplyPreset
// throws InputError for an unknown name.
template <class T>
concept Presettable = requires(T& t, const std::string& name) { t.ApplyPreset(name); };

// The parsed YAML tree of one config plus where its values came from.
struct ConfigDocument {
  YAML::Node root;
  std::string file;  // the YAML file, empty when only defaults are used
  // Dotted key -> the override as typed ("camera.width=640").
  std::map<std::string, std::string> overrides;
  // Where overrides come from, for messages ("command line 'k=v': ..."); an
  // experiment's variants name their file and list entry instead.
  std::string override_origin = "command line";
};

// Loads a YAML file (InputError with file:line:column on a syntax error, or
// when the file is missing). An empty path gives an empty document.
ConfigDocument LoadConfigDocument(const std::filesystem::path& file);

// Levenshtein distance, for "did you mean" suggestions.
size_t EditDistance(std::string_view a, std::string_view b);
// The candidate closest to `key`, or "" when none is reasonably close.
std::string ClosestKey(std::string_view key, const std::vector<std::string>& candidates);
// Shortest round-trip text of a double, always readable back as a float
// ("0.1", "7.0", "1e-05").
std::string FormatDouble(double v);
// Shortest round-trip text for messages ("0.1", "7", "1e-05").
std::string FormatNumber(double v);

namespace config_detail {

// Lists the dotted paths of every leaf field (for overrides and suggestions).
class KeyLister {
 public:
  explicit KeyLister(std::string prefix = "") : prefix_(std::move(prefix)) {}
  template <class T, class... Extra>
  void operator()(const char* name, T& value, const char* doc, const Extra&...) {
    const std::string path = prefix_.empty() ? name : prefix_ + "." + name;
    if constexpr (Visitable<T, KeyLister>) {
      KeyLister sub(path);
      value.Visit(sub);
      keys_.insert(keys_.end(), sub.keys_.begin(), sub.keys_.end());
      groups_.push_back(path);
      groups_.insert(groups_.end(), sub.groups_.begin(), sub.groups_.end());
    } else {
      keys_.push_back(path);
    }
  }
  const std::vector<std::string>& keys() const { return keys_; }
  const std::vector<std::string>& groups() const { return groups_; }

 private:
  std::string prefix_;
  std::vector<std::string> keys_;
  std::vector<std::string> groups_;
};

// Reads fields from a YAML map, strictly.
class YamlReader {
 public:
  YamlReader(const ConfigDocument& doc, YAML::Node node, std::string prefix)
      : doc_(doc), node_(std::move(node)), prefix_(std::move(prefix)) {}

  template <class T, class... Extra>
  void operator()(const char* name, T& value, const char* doc, const Extra&... extra) {
    names_.push_back(name);
    if (!node_ || !node_.IsMap()) return;
    const YAML::Node child = node_[name];
    if (!child) return;
    const std::string path = Path(name);
    if constexpr (Visitable<T, YamlReader>) {
      if (!child.IsMap() && !child.IsNull())
        Fail(child, path, "expected a map of keys under '" + path + "'");
      Read(value, child, path);
    } else {
      Decode(child, path, value);
      (Check(child, path, value, extra), ...);
    }
  }

  // Reads a whole struct from `node`, then checks for unknown keys and runs
  // the struct's Validate().
  template <class T>
  void Read(T& value, const YAML::Node& node, const std::string& path) {
    YamlReader sub(doc_, node, path);
    if constexpr (Presettable<T>) {
      if (node && node.IsMap() && node["preset"]) {
        const std::string key = path.empty() ? "preset" : path + ".preset";
        std::string name;
        Decode(node["preset"], key, name);
        try {
          value.ApplyPreset(name);
        } catch (const InputError& e) {
          Fail(node["preset"], key, key + " = '" + name + "': " + e.what());
        }
      }
    }
    value.Visit(sub);
    // Every key below this struct, relative to it: an unknown key may be a
    // field that lives in a nested block ("spur_nodes" -> "spur.spur_nodes").
    KeyLister below;
    T probe = value;
    probe.Visit(below);
    std::vector<std::string> nested = below.groups();
    nested.insert(nested.end(), below.keys().begin(), below.keys().end());
    sub.RejectUnknownKeys(nested);
    if constexpr (Validatable<T>) {
      try {
        value.Validate();
      } catch (const InputError& e) {
        throw InputError(ValidationOrigin(node, path, e.what()) + (path.empty() ? "" : path + ": ") +
                         e.what());
      }
    }
  }

  // `nested`: the dotted paths of every field and block below this struct.
  void RejectUnknownKeys(const std::vector<std::string>& nested) const;

 private:
  std::string Path(const char* name) const { return prefix_.empty() ? name : prefix_ + "." + name; }
  // "file:line: " or "command line 'k=v': " for messages.
  std::string Origin(const YAML::Node& node, const std::string& path) const;
  // Origin of a failed cross-field check of the struct at `path`: the
  // override that set a field the message names, else the struct's place.
  std::string ValidationOrigin(const YAML::Node& node, const std::string& path,
                               const std::string& message) const;
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& path,
                         const std::string& message) const;

  void Decode(const YAML::Node& n, const std::string& path, double& v) const;
  void Decode(const YAML::Node& n, const std::string& path, int& v) const;
  void Decode(const YAML::Node& n, const std::string& path, uint64_t& v) const;
  void Decode(const YAML::Node& n, const std::string& path, bool& v) const;
  void Decode(const YAML::Node& n, const std::string& path, std::string& v) const;
  void Decode(const YAML::Node& n, const std::string& path, std::vector<double>& v) const;
  void Decode(const YAML::Node& n, const std::string& path, std::vector<std::string>& v) const;

  template <class T>
  void Check(const YAML::Node& n, const std::string& path, const T& v, const Range& r) const {
    if constexpr (std::is_arithmetic_v<T>) {
      CheckRange(n, path, double(v), r);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      for (double x : v) CheckRange(n, path, x, r);
    }
  }
  template <class T>
  void Check(const YAML::Node& n, const std::string& path, const T& v, const Choices& c) const {
    if constexpr (std::is_same_v<T, std::string>) CheckChoice(n, path, v, c);
  }
  void CheckRange(const YAML::Node& n, const std::string& path, double v, const Range& r) const;
  void CheckChoice(const YAML::Node& n, const std::string& path, const std::string& v,
                   const Choices& c) const;

  const ConfigDocument& doc_;
  YAML::Node node_;
  std::string prefix_;
  std::vector<std::string> names_;
};

// Writes fields as JSON (plant.json "params", summary metadata).
class JsonWriter {
 public:
  template <class T, class... Extra>
  void operator()(const char* name, const T& value, const char*, const Extra&...) {
    if constexpr (Visitable<T, JsonWriter>) {
      JsonWriter sub;
      const_cast<T&>(value).Visit(sub);
      json_[name] = sub.json_;
    } else {
      json_[name] = value;
    }
  }
  Json json_ = Json::object();
};

// Writes fields as commented YAML.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  template <class T, class... Extra>
  void operator()(const char* name, const T& value, const char* doc, const Extra&... extra) {
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (Visitable<T, YamlWriter>) {
      out_ << YAML::BeginMap;
      YamlWriter sub(out_);
      const_cast<T&>(value).Visit(sub);
      out_ << YAML::EndMap;
    } else {
      Emit(value);
      std::string note = doc;
      (AddNote(note, extra), ...);
      if (!note.empty()) out_ << YAML::Comment(note);
    }
  }

 private:
  void Emit(double v);
  void Emit(int v) { out_ << v; }
  void Emit(uint64_t v) { out_ << v; }
  void Emit(bool v) { out_ << (v ? "true" : "false"); }
  void Emit(const std::string& v);
  void Emit(const std::vector<double>& v);
  void Emit(const std::vector<std::string>& v);
  static void AddNote(std::string& note, const Range& r);
  static void AddNote(std::string& note, const Choices& c);

  YAML::Emitter& out_;
};

void ApplyOverride(ConfigDocument& doc, const std::string& assignment,
                   const KeyLister& keys);

}  // namespace config_detail

// Reads a Params struct from `doc` (defaults for what the document omits).
template <class T>
T ReadConfig(const ConfigDocument& doc) {
  T value{};
  config_detail::YamlReader reader(doc, doc.root, "");
  reader.Read(value, doc.root, "");
  return value;
}

// Loads `file` (may be empty), applies `key=value` overrides, reads T.
template <class T>
T LoadConfig(const std::filesystem::path& file, const std::vector<std::string>& overrides,
             ConfigDocument* out_doc = nullptr) {
  ConfigDocument doc = LoadConfigDocument(file);
  T defaults{};
  config_detail::KeyLister keys;
  defaults.Visit(keys);
  for (const auto& o : overrides) config_detail::ApplyOverride(doc, o, keys);
  T value = ReadConfig<T>(doc);
  if (out_doc) *out_doc = doc;
  return value;
}

// Reads one sub-struct `value` from an arbitrary YAML node (e.g. a block of a
// scene file), with strict keys, `where` naming the origin.
template <class T>
T ReadConfigNode(const YAML::Node& node, const std::string& file, const std::string& path) {
  ConfigDocument doc;
  doc.root = node;
  doc.file = file;
  T value{};
  config_detail::YamlReader reader(doc, node, path);
  reader.Read(value, node, path);
  return value;
}

template <class T>
std::string ToYaml(const T& value) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  config_detail::YamlWriter w(out);
  const_cast<T&>(value).Visit(w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

template <class T>
Json ToJson(const T& value) {
  config_detail::JsonWriter w;
  const_cast<T&>(value).Visit(w);
  return w.json_;
}

// Reads a Params struct from JSON (e.g. plant.json "params"); JSON is YAML.
template <class T>
T FromJson(const Json& j, const std::string& where) {
  ConfigDocument doc;
  doc.root = YAML::Load(j.dump());
  doc.file = where;
  return ReadConfig<T>(doc);
}

}  // namespace pb
