#include "core/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace pb {

ConfigDocument LoadConfigDocument(const std::filesystem::path& file) {
  ConfigDocument doc;
  if (file.empty()) return doc;
  doc.file = file.string();
  const std::string text = ReadTextFile(file);
  try {
    doc.root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream os;
    os << doc.file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
       << ": malformed YAML: " << e.msg;
    throw InputError(os.str());
  }
  if (!doc.root.IsNull() && !doc.root.IsMap())
    throw InputError(doc.file + ":1: expected a map of keys at the top level");
  return doc;
}

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ClosestKey(std::string_view key, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    // Compare the last path component too, so "camera.widht" finds
    // "camera.width" and "widht" finds "width".
    size_t d = EditDistance(key, c);
    const auto dot = c.rfind('.');
    if (dot != std::string::npos && key.find('.') == std::string_view::npos)
      d = std::min(d, EditDistance(key, std::string_view(c).substr(dot + 1)));
    // A key that spells out or abbreviates a valid key ("absolute" for "abs").
    const std::string_view last = dot == std::string::npos ? std::string_view(c) : std::string_view(c).substr(dot + 1);
    if (std::min(key.size(), last.size()) >= 3 && (key.starts_with(last) || last.starts_with(key)))
      d = std::min<size_t>(d, 1);
    // The same field under another block: a key that moved
    // ("rules.spur_nodes" -> "rules.spur.spur_nodes").
    const auto key_dot = key.rfind('.');
    if (key_dot != std::string_view::npos && last.size() >= 3 && key.substr(key_dot + 1) == last)
      d = std::min<size_t>(d, 1);
    // A block that moved under another ("deleafing.k" -> "rules.deleafing.k").
    if (c.size() > key.size() && c.ends_with(key) && c[c.size() - key.size() - 1] == '.')
      d = std::min<size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const size_t limit = std::max<size_t>(3, key.size() / 2);
  return best_d <= limit ? best : "";
}

std::string FormatNumber(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string FormatDouble(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  // Keep a decimal point so the value reads back as a float.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace config_detail {

std::string YamlReader::Origin(const YAML::Node& node, const std::string& path) const {
  for (const auto& [key, typed] : doc_.overrides) {
    if (key == path || (path.size() > key.size() && path.compare(0, key.size() + 1, key + ".") == 0) ||
        (key.size() > path.size() && key.compare(0, path.size() + 1, path + ".") == 0 && !path.empty()))
      return doc_.override_origin + " '" + typed + "': ";
  }
  const YAML::Mark mark = node.Mark();
  const std::string file = doc_.file.empty() ? "<defaults>" : doc_.file;
  if (mark.line >= 0) return file + ":" + std::to_string(mark.line + 1) + ": ";
  return file + ": ";
}

std::string YamlReader::ValidationOrigin(const YAML::Node& node, const std::string& path,
                                         const std::string& message) const {
  for (const auto& [key, typed] : doc_.overrides) {
    const std::string prefix = path.empty() ? "" : path + ".";
    if (key.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string field = key.substr(prefix.size());
    if (message.find(field) != std::string::npos) return doc_.override_origin + " '" + typed + "': ";
  }
  const YAML::Mark mark = node.Mark();
  const std::string file = doc_.file.empty() ? "<defaults>" : doc_.file;
  if (mark.line >= 0) return file + ":" + std::to_string(mark.line + 1) + ": ";
  return file + ": ";
}

void YamlReader::Fail(const YAML::Node& node, const std::string& path,
                      const std::string& message) const {
  throw InputError(Origin(node, path) + message);
}

void YamlReader::RejectUnknownKeys(const std::vector<std::string>& nested) const {
  if (!node_ || !node_.IsMap()) return;
  // This level's fields first, so that a typo finds its sibling before a
  // field of the same name deeper down.
  std::vector<std::string> candidates = names_;
  candidates.insert(candidates.end(), nested.begin(), nested.end());
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(names_.begin(), names_.end(), key) != names_.end()) continue;
    const std::string path = Path(key.c_str());
    const std::string near = ClosestKey(key, candidates);
    std::string msg = "unknown key '" + path + "'";
    if (!near.empty()) msg += " (did you mean '" + Path(near.c_str()) + "'?)";
    Fail(kv.first, path, msg);
  }
}

namespace {
std::string Scalar(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string("<non-scalar>"); }
}  // namespace

void YamlReader::Decode(const YAML::Node& n, const std::string& path, double& v) const {
  if (!n.IsScalar()) Fail(n, path, path + ": expected a number");
  const std::string s = n.Scalar();
  double x = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(x))
    Fail(n, path, path + " = '" + s + "': expected a finite number");
  v = x;
}

void YamlReader::Decode(const YAML::Node& n, const std::string& path, int& v) const {
  if (!n.IsScalar()) Fail(n, path, path + ": expected an integer");
  const std::string s = n.Scalar();
  long long x = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size() || x < INT32_MIN || x > INT32_MAX)
    Fail(n, path, path + " = '" + s + "': expected an integer");
  v = int(x);
}

void YamlReader::Decode(const YAML::Node& n, const std::string& path, uint64_t& v) const {
  if (!n.IsScalar()) Fail(n, path, path + ": expected a non-negative integer");
  const std::string s = n.Scalar();
  uint64_t x = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), x);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size())
    Fail(n, path, path + " = '" + s + "': expected a non-negative integer");
  v = x;
}

void YamlReader::Decode(const YAML::Node& n, const std::string& path, bool& v) const {
  const std::string s = Scalar(n);
  if (s == "true" || s == "True" || s == "yes" || s == "on") {
    v = true;
  } else if (s == "false" || s == "False" || s == "no" || s == "off") {
    v = false;
  } else {
    Fail(n, path, path + " = '" + s + "': expected true or false");
  }
}

void YamlReader::Decode(const YAML::Node& n, const std::string& path, std::string& v) const {
  if (!n.IsScalar()) Fail(n, path, path + ": expected a string");
  v = n.Scalar();
}

void YamlReader::Decode(const YAML::Node& n, const std::string& path, std::vector<double>& v) const {
  if (!n.IsSequence()) Fail(n, path, path + ": expected a list of numbers, e.g. [0.1, 0.2]");
  v.clear();
  for (const auto& item : n) {
    double x = 0;
    Decode(item, path, x);
    v.push_back(x);
  }
}

void YamlReader::Decode(const YAML::Node& n, const std::string& path,
                        std::vector<std::string>& v) const {
  if (!n.IsSequence()) Fail(n, path, path + ": expected a list of strings");
  v.clear();
  for (const auto& item : n) {
    std::string x;
    Decode(item, path, x);
    v.push_back(x);
  }
}

void YamlReader::CheckRange(const YAML::Node& n, const std::string& path, double v,
                            const Range& r) const {
  if (v < r.min || v > r.max) {
    Fail(n, path, path + " = " + FormatNumber(v) + ": out of range, must be in [" +
                      FormatNumber(r.min) + ", " + FormatNumber(r.max) + "]");
  }
}

void YamlReader::CheckChoice(const YAML::Node& n, const std::string& path, const std::string& v,
                             const Choices& c) const {
  if (std::find(c.values.begin(), c.values.end(), v) != c.values.end()) return;
  std::string list;
  for (const auto& x : c.values) list += (list.empty() ? "" : ", ") + x;
  std::string msg = path + " = '" + v + "': unknown value, expected one of: " + list;
  const std::string near = ClosestKey(v, c.values);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  Fail(n, path, msg);
}

void YamlWriter::Emit(double v) { out_ << FormatDouble(v); }

void YamlWriter::Emit(const std::string& v) {
  // Quote strings that YAML would read as something else.
  bool plain = !v.empty() && v.find_first_of(":#{}[],&*!|>'\"%@`") == std::string::npos &&
               v != "true" && v != "false" && v != "null" && v != "~";
  if (plain) {
    double d;
    const auto res = std::from_chars(v.data(), v.data() + v.size(), d);
    if (res.ec == std::errc() && res.ptr == v.data() + v.size()) plain = false;
  }
  if (plain) {
    out_ << v;
  } else {
    out_ << YAML::DoubleQuoted << v;
  }
}

void YamlWriter::Emit(const std::vector<double>& v) {
  out_ << YAML::Flow << YAML::BeginSeq;
  for (double x : v) out_ << FormatDouble(x);
  out_ << YAML::EndSeq;
}

void YamlWriter::Emit(const std::vector<std::string>& v) {
  out_ << YAML::Flow << YAML::BeginSeq;
  for (const auto& x : v) Emit(x);
  out_ << YAML::EndSeq;
}

void YamlWriter::AddNote(std::string& note, const Range& r) {
  note += (note.empty() ? "" : "; ") + std::string("range [") + FormatNumber(r.min) + ", " +
          FormatNumber(r.max) + "]";
}

void YamlWriter::AddNote(std::string& note, const Choices& c) {
  std::string list;
  for (const auto& x : c.values) list += (list.empty() ? "" : "|") + x;
  note += (note.empty() ? "" : "; ") + list;
}

void ApplyOverride(ConfigDocument& doc, const std::string& assignment, const KeyLister& keys) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(doc.override_origin + " '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  const auto& valid = keys.keys();
  if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
    const auto& groups = keys.groups();
    if (std::find(groups.begin(), groups.end(), key) != groups.end())
      throw InputError(doc.override_origin + " '" + assignment + "': '" + key +
                       "' is a group of keys; set one of its keys, e.g. '" + key + "." +
                       [&] {
                         for (const auto& k : valid)
                           if (k.rfind(key + ".", 0) == 0) return k.substr(key.size() + 1);
                         return std::string("...");
                       }() + "=...'");
    const std::string near = ClosestKey(key, valid);
    throw InputError(doc.override_origin + " '" + assignment + "': unknown key '" + key + "'" +
                     (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception&) {
    parsed = YAML::Node(value);
  }
  if (parsed.IsNull()) parsed = YAML::Node(value);
  if (!doc.root || !doc.root.IsMap()) doc.root = YAML::Node(YAML::NodeType::Map);
  // Walk/create the maps along the dotted path; yaml-cpp nodes are handles,
  // so assigning through `cur` edits the tree.
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  std::vector<YAML::Node> chain{doc.root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsMap()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = parsed;
  doc.overrides[key] = assignment;
}

}  // namespace config_detail
}  // namespace pb
