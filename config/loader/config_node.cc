#include "config/loader/config_node.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>

#include <fmt/format.h>

namespace hils::config {

namespace fs = std::filesystem;

// Every node of every file of one document knows the file and line it was written in: yaml-cpp
// marks carry a line but no file, and merged mappings are new nodes without a mark.
struct Document {
  struct Origin {
    YAML::Node node;
    std::string file;
    int line = 0;
  };
  std::vector<Origin> origins;
  std::vector<std::string> files;
  std::vector<Fallback> fallbacks;
  std::set<std::string> fallback_keys;
  YAML::Node merged;
  YAML::Node resolved{YAML::NodeType::Map};

  const Origin* Find(const YAML::Node& n) const {
    if (!n.IsDefined()) return nullptr;
    for (const Origin& o : origins) {
      if (o.node.is(n)) return &o;
    }
    return nullptr;
  }
  void Add(const YAML::Node& n, const std::string& file) {
    origins.push_back({n, file, n.Mark().line + 1});
    if (n.IsMap()) {
      for (const auto& kv : n) {
        Add(kv.first, file);
        Add(kv.second, file);
      }
    } else if (n.IsSequence()) {
      for (const auto& e : n) Add(e, file);
    }
  }
};

namespace {

bool FindKey(const YAML::Node& map, const std::string& key, YAML::Node* k, YAML::Node* v) {
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) {
      *k = kv.first;
      *v = kv.second;
      return true;
    }
  }
  return false;
}

// `over` merged onto `base` (both mappings) as a new mapping: base's keys in base's order, then
// the keys only `over` has. Mappings merge recursively, anything else in `over` replaces, and a
// null in `over` deletes the inherited key. The key and value nodes are the files' own, so each
// keeps its file and line; `skip` (the root's `base`) is left out. `file` is a copy: the caller's
// is often an Origin in doc->origins, which the recursion's push_back may reallocate.
YAML::Node Merge(Document* doc, const YAML::Node& over, const YAML::Node& base,
                 const std::string file, int line, const std::string& skip) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : base) {
    const std::string key = kv.first.Scalar();
    YAML::Node ok, ov;
    if (!FindKey(over, key, &ok, &ov)) {
      out.force_insert(kv.first, kv.second);
      continue;
    }
    if (key == skip) continue;
    if (ov.IsNull()) continue;  // `key: ~` deletes the inherited key
    if (ov.IsMap() && kv.second.IsMap()) {
      const Document::Origin* o = doc->Find(ov);
      out.force_insert(ok, Merge(doc, ov, kv.second, o ? o->file : file, o ? o->line : line, ""));
    } else {
      out.force_insert(ok, ov);
    }
  }
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    YAML::Node bk, bv;
    if (key == skip || FindKey(base, key, &bk, &bv)) continue;
    out.force_insert(kv.first, kv.second);
  }
  doc->origins.push_back({out, file, line});
  return out;
}

std::string Canonical(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? path : p.string();
}

// YAML lets a mapping repeat a key and the parser keeps one of them: refuse it, naming both lines
// (the second value would never be checked, nor used).
void RefuseDuplicateKeys(const YAML::Node& n, const std::string& path, const std::string& prefix) {
  if (n.IsSequence()) {
    for (const YAML::Node& e : n) RefuseDuplicateKeys(e, path, prefix);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> seen;  // key -> line
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    const auto [where, fresh] = seen.emplace(key, line);
    if (!fresh) {
      throw ConfigError(fmt::format("{}:{}: {}: given twice (first on line {}); keep one", path,
                                    line, name, where->second));
    }
    RefuseDuplicateKeys(it->second, path, name);
  }
}

// Parses one file (or `text`) and, through its `base:`, the chain below it; `chain` holds the
// canonical paths of the files that include this one.
YAML::Node LoadTree(Document* doc, const std::string& path, const std::string* text,
                    std::vector<std::string>* chain, bool inherit = true) {
  YAML::Node root;
  try {
    root = text ? YAML::Load(*text) : YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(fmt::format("{}: cannot open file", path));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw ConfigError(fmt::format("{}:1: expected a mapping at top level", path));
  RefuseDuplicateKeys(root, path, "");
  doc->Add(root, path);
  doc->files.push_back(path);
  const YAML::Node& croot = root;
  const YAML::Node b = croot["base"];
  if (!inherit || !b.IsDefined()) return root;
  const int line = b.Mark().line + 1;
  if (!b.IsScalar() || b.Scalar().empty()) {
    throw ConfigError(fmt::format("{}:{}: base: expected a file name", path, line));
  }
  fs::path base = b.Scalar();
  if (base.is_relative()) base = fs::path(path).parent_path() / base;
  const std::string canonical = Canonical(base.string());
  for (size_t i = 0; i < chain->size(); ++i) {
    if ((*chain)[i] != canonical) continue;
    std::string cycle;
    for (size_t j = i; j < chain->size(); ++j)
      cycle += fs::path((*chain)[j]).filename().string() + " -> ";
    throw ConfigError(fmt::format("{}:{}: base: circular inheritance: {}{}", path, line, cycle,
                                  base.filename().string()));
  }
  std::error_code ec;
  if (!fs::is_regular_file(base, ec)) {
    throw ConfigError(
        fmt::format("{}:{}: base: cannot open file \"{}\"", path, line, base.string()));
  }
  chain->push_back(canonical);
  const YAML::Node resolved_base = LoadTree(doc, base.string(), nullptr, chain);
  chain->pop_back();
  return Merge(doc, root, resolved_base, path, root.Mark().line + 1, "base");
}

}  // namespace

Node::Node(YAML::Node node, std::shared_ptr<Document> doc, std::string path, YAML::Node out,
           std::string file, int line)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      line_(line),
      used_(std::make_shared<std::set<std::string>>()),
      doc_(std::move(doc)),
      out_(std::move(out)) {}

Node Node::FromDocument(std::shared_ptr<Document> doc) {
  const Document::Origin* o = doc->Find(doc->merged);
  const int line = o ? o->line : doc->merged.Mark().line + 1;
  YAML::Node merged = doc->merged, resolved = doc->resolved;
  const std::string file = doc->files.front();
  return Node(merged, std::move(doc), "", resolved, file, line);
}

Node Node::LoadFile(const std::string& path) {
  auto doc = std::make_shared<Document>();
  std::vector<std::string> chain{Canonical(path)};
  doc->merged = LoadTree(doc.get(), path, nullptr, &chain);
  return FromDocument(std::move(doc));
}

Node Node::LoadFileAsIs(const std::string& path) {
  auto doc = std::make_shared<Document>();
  std::vector<std::string> chain{Canonical(path)};
  doc->merged = LoadTree(doc.get(), path, nullptr, &chain, false);
  return FromDocument(std::move(doc));
}

Node Node::LoadString(const std::string& text, const std::string& name) {
  auto doc = std::make_shared<Document>();
  std::vector<std::string> chain{Canonical(name)};
  doc->merged = LoadTree(doc.get(), name, &text, &chain);
  return FromDocument(std::move(doc));
}

namespace {

// Records `n` (and everything under it) as written at file:line.
void AddAt(Document* doc, const YAML::Node& n, const std::string& file, int line) {
  doc->origins.push_back({n, file, line});
  if (n.IsMap()) {
    for (const auto& kv : n) {
      AddAt(doc, kv.first, file, line);
      AddAt(doc, kv.second, file, line);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) AddAt(doc, e, file, line);
  }
}

}  // namespace

Node Node::LoadFileWithOverrides(const std::string& path, const std::vector<Override>& overrides,
                                 const std::string& overlay_file) {
  auto doc = std::make_shared<Document>();
  doc->files.push_back(overlay_file);
  std::vector<std::string> chain{Canonical(overlay_file), Canonical(path)};
  const YAML::Node base = LoadTree(doc.get(), path, nullptr, &chain);
  YAML::Node over(YAML::NodeType::Map);
  const int first_line = overrides.empty() ? 1 : overrides.front().line;
  std::map<std::string, int> given;  // dotted key -> line
  for (const Override& o : overrides) {
    const auto [where, fresh] = given.emplace(o.key, o.line);
    if (!fresh) {
      throw ConfigError(fmt::format("{}:{}: {}: given twice (first on line {}); keep one", o.file,
                                    o.line, o.key, where->second));
    }
    YAML::Node map = over;
    size_t from = 0;
    std::string prefix;
    for (;;) {
      const size_t dot = o.key.find('.', from);
      const std::string part = o.key.substr(from, dot == std::string::npos ? dot : dot - from);
      prefix += (prefix.empty() ? "" : ".") + part;
      if (part.empty())
        throw ConfigError(fmt::format("{}:{}: {}: empty key", o.file, o.line, o.key));
      YAML::Node k, v;
      const bool has = FindKey(map, part, &k, &v);
      if (dot == std::string::npos) {
        if (has) {
          throw ConfigError(
              fmt::format("{}:{}: {}: also given by another key's mapping", o.file, o.line, o.key));
        }
        const YAML::Node key(part), value = YAML::Clone(o.value);
        AddAt(doc.get(), key, o.file, o.line);
        AddAt(doc.get(), value, o.file, o.line);
        map.force_insert(key, value);
        break;
      }
      if (has && !v.IsMap()) {
        throw ConfigError(fmt::format("{}:{}: {}: {} is given a value, not a mapping", o.file,
                                      o.line, o.key, prefix));
      }
      if (!has) {
        k = YAML::Node(part);
        v = YAML::Node(YAML::NodeType::Map);
        doc->origins.push_back({k, o.file, o.line});
        doc->origins.push_back({v, o.file, o.line});
        map.force_insert(k, v);
      }
      map.reset(v);
      from = dot + 1;
    }
  }
  doc->origins.push_back({over, overlay_file, first_line});
  doc->merged = Merge(doc.get(), over, base, overlay_file, first_line, "");
  return FromDocument(std::move(doc));
}

std::string Node::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int Node::LineOf(const YAML::Node& n) const {
  if (const Document::Origin* o = doc_->Find(n)) return o->line;
  if (!n.IsDefined()) return line_;
  const int l = n.Mark().line;
  return l >= 0 ? l + 1 : line_;
}

std::string Node::FileOfNode(const YAML::Node& n) const {
  const Document::Origin* o = doc_->Find(n);
  return o ? o->file : file_;
}

std::string Node::FileOf(const std::string& key) const {
  if (!node_.IsMap()) return file_;
  return FileOfNode(node_[key]);
}

void Node::FailAt(const YAML::Node& n, const std::string& key, const std::string& message) const {
  throw ConfigError(fmt::format("{}:{}: {}: {}", FileOfNode(n), LineOf(n), KeyPath(key), message));
}

void Node::Fail(const std::string& message) const {
  throw ConfigError(
      fmt::format("{}:{}: {}: {}", file_, line_, path_.empty() ? "<root>" : path_, message));
}

void Node::Fail(const std::string& key, const std::string& message) const {
  if (node_.IsMap() && node_[key]) FailAt(node_[key], key, message);
  throw ConfigError(fmt::format("{}:{}: {}: {}", file_, line_, KeyPath(key), message));
}

bool Node::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node Node::Get(const std::string& key) const {
  used_->insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

void Node::Record(const std::string& key, const YAML::Node& value) const {
  YAML::Node out = out_;
  out[key] = value;
}

void Node::RecordFallback(const std::string& key, const std::string& text) const {
  used_->insert(key);
  Record(key, YAML::Node(text));
  doc_->fallbacks.push_back({KeyPath(key), text, fmt::format("{}:{}", file_, line_)});
  doc_->fallback_keys.insert(KeyPath(key));
}

YAML::Node Node::OutChild(const std::string& key, YAML::NodeType::value type) const {
  YAML::Node out = out_;
  const YAML::Node& cout = out;
  const YAML::Node existing = cout[key];
  if (!existing.IsDefined() || existing.Type() != type) out[key] = YAML::Node(type);
  return out[key];
}

double Node::ParseNumber(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) FailAt(n, key, "expected a number");
  const std::string s = n.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0' || !std::isfinite(v)) {
    FailAt(n, key, fmt::format("expected a number, got \"{}\"", s));
  }
  return v;
}

double Node::Number(const std::string& key, double min, double max) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing value (a number is required)");
  const double v = ParseNumber(n, key);
  if (v < min || v > max) FailAt(n, key, fmt::format("{} is out of range [{}, {}]", v, min, max));
  Record(key, YAML::Node(n.Scalar()));
  return v;
}

double Node::Number(const std::string& key, double min, double max, double fallback) const {
  if (!Has(key)) {
    RecordFallback(key, fmt::format("{}", fallback));
    return fallback;
  }
  return Number(key, min, max);
}

long long Node::Integer(const std::string& key, long long min, long long max) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing value (an integer is required)");
  if (!n.IsScalar()) FailAt(n, key, "expected an integer");
  const std::string s = n.Scalar();
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 0);
  if (s.empty() || *end != '\0') FailAt(n, key, fmt::format("expected an integer, got \"{}\"", s));
  if (v < min || v > max) FailAt(n, key, fmt::format("{} is out of range [{}, {}]", v, min, max));
  Record(key, YAML::Node(s));
  return v;
}

long long Node::Integer(const std::string& key, long long min, long long max,
                        long long fallback) const {
  if (!Has(key)) {
    RecordFallback(key, fmt::format("{}", fallback));
    return fallback;
  }
  return Integer(key, min, max);
}

bool Node::Bool(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing value (true or false is required)");
  if (!n.IsScalar()) FailAt(n, key, "expected true or false");
  const std::string s = n.Scalar();
  bool v = false;
  if (s == "true" || s == "True" || s == "yes") {
    v = true;
  } else if (!(s == "false" || s == "False" || s == "no")) {
    FailAt(n, key, fmt::format("expected true or false, got \"{}\"", s));
  }
  Record(key, YAML::Node(v ? "true" : "false"));
  return v;
}

bool Node::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) {
    RecordFallback(key, fallback ? "true" : "false");
    return fallback;
  }
  return Bool(key);
}

std::string Node::String(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing value (a string is required)");
  if (!n.IsScalar()) FailAt(n, key, "expected a string");
  Record(key, YAML::Node(n.Scalar()));
  return n.Scalar();
}

std::string Node::String(const std::string& key, const std::string& fallback) const {
  if (!Has(key)) {
    RecordFallback(key, fallback);
    return fallback;
  }
  return String(key);
}

std::string Node::Path(const std::string& key) const {
  fs::path p = String(key);
  if (p.is_relative()) p = fs::path(FileOf(key)).parent_path() / p;
  // The resolved document may be written anywhere: it names the file absolutely.
  Record(key, YAML::Node(fs::absolute(p).lexically_normal().string()));
  return p.string();
}

std::string Node::Choice(const std::string& key, std::initializer_list<const char*> choices) const {
  const std::string s = String(key);
  std::string all;
  for (const char* c : choices) {
    if (s == c) return s;
    all += (all.empty() ? "" : ", ") + std::string(c);
  }
  FailAt(Get(key), key, fmt::format("\"{}\" is not one of: {}", s, all));
}

std::string Node::Choice(const std::string& key, std::initializer_list<const char*> choices,
                         const std::string& fallback) const {
  if (!Has(key)) {
    RecordFallback(key, fallback);
    return fallback;
  }
  return Choice(key, choices);
}

std::vector<double> Node::Numbers(const std::string& key, double min, double max, size_t min_len,
                                  size_t max_len) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing value (a list of numbers is required)");
  if (!n.IsSequence()) FailAt(n, key, "expected a list of numbers");
  if (n.size() < min_len || n.size() > max_len) {
    FailAt(n, key, fmt::format("expected {} to {} numbers, got {}", min_len, max_len, n.size()));
  }
  std::vector<double> out;
  YAML::Node rec(YAML::NodeType::Sequence);
  rec.SetStyle(YAML::EmitterStyle::Flow);
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = fmt::format("{}[{}]", key, i);
    const double v = ParseNumber(n[i], k);
    if (v < min || v > max)
      FailAt(n[i], k, fmt::format("{} is out of range [{}, {}]", v, min, max));
    out.push_back(v);
    rec.push_back(n[i].Scalar());
  }
  Record(key, rec);
  return out;
}

std::vector<double> Node::Numbers(const std::string& key, double min, double max, size_t min_len,
                                  size_t max_len, const std::vector<double>& fallback) const {
  if (Has(key)) return Numbers(key, min, max, min_len, max_len);
  std::string text;
  YAML::Node rec(YAML::NodeType::Sequence);
  rec.SetStyle(YAML::EmitterStyle::Flow);
  for (double v : fallback) {
    const std::string s = fmt::format("{}", v);
    text += (text.empty() ? "[" : ", ") + s;
    rec.push_back(s);
  }
  RecordFallback(key, text + "]");
  Record(key, rec);
  return fallback;
}

std::vector<std::string> Node::Strings(const std::string& key) const {
  const YAML::Node n = Get(key);
  std::vector<std::string> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) FailAt(n, key, "expected a list of strings");
  YAML::Node rec(YAML::NodeType::Sequence);
  rec.SetStyle(YAML::EmitterStyle::Flow);
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) FailAt(n[i], fmt::format("{}[{}]", key, i), "expected a string");
    out.push_back(n[i].Scalar());
    rec.push_back(n[i].Scalar());
  }
  Record(key, rec);
  return out;
}

Node Node::Child(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing section");
  if (!n.IsMap()) FailAt(n, key, "expected a mapping");
  return Node(n, doc_, KeyPath(key), OutChild(key, YAML::NodeType::Map), FileOfNode(n), LineOf(n));
}

std::optional<Node> Node::OptionalChild(const std::string& key) const {
  if (!Has(key)) {
    used_->insert(key);
    return std::nullopt;
  }
  return Child(key);
}

Node Node::Section(const std::string& key) const {
  if (Has(key)) return Child(key);
  used_->insert(key);
  return Node(YAML::Node(YAML::NodeType::Map), doc_, KeyPath(key),
              OutChild(key, YAML::NodeType::Map), file_, line_);
}

std::vector<Node> Node::List(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsDefined() || n.IsNull()) Fail(key, "missing list");
  if (!n.IsSequence()) FailAt(n, key, "expected a list");
  YAML::Node rec = OutChild(key, YAML::NodeType::Sequence);
  std::vector<Node> out;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) FailAt(n[i], fmt::format("{}[{}]", key, i), "expected a mapping");
    if (rec.size() <= i) rec.push_back(YAML::Node(YAML::NodeType::Map));
    out.push_back(Node(n[i], doc_, fmt::format("{}[{}]", KeyPath(key), i), rec[i], FileOfNode(n[i]),
                       LineOf(n[i])));
  }
  return out;
}

void Node::Finish() const { Finish(std::string()); }

// A key that is itself a list or a mapping (`{[a, b]: 1}`, `? {a: 1}`) names nothing a reader asks
// for: refused as such (as<std::string>() threw YAML::TypedBadConversion past every caller).
constexpr const char* kNonScalarKey = "a key must be a name, not a list or a mapping";

void Node::Finish(const std::string& hint) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) FailAt(kv.first, "?", kNonScalarKey);
    const std::string key = kv.first.Scalar();
    if (!used_->count(key))
      FailAt(kv.first, key, hint.empty() ? "unknown key" : "unknown key: " + hint);
  }
}

void Node::Finish(std::vector<std::string>* errors, bool* ok) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      errors->push_back(fmt::format("{}:{}: {}: {}", FileOfNode(kv.first), LineOf(kv.first),
                                    KeyPath("?"), kNonScalarKey));
      *ok = false;
      continue;
    }
    const std::string key = kv.first.Scalar();
    if (used_->count(key)) continue;
    errors->push_back(fmt::format("{}:{}: {}: unknown key", FileOfNode(kv.first), LineOf(kv.first),
                                  KeyPath(key)));
    *ok = false;
  }
}

const std::vector<std::string>& Node::files() const { return doc_->files; }

const std::vector<Fallback>& Node::fallbacks() const { return doc_->fallbacks; }

std::string Node::MergedYaml() const {
  YAML::Emitter e;
  e << doc_->merged;
  return std::string(e.c_str()) + "\n";
}

namespace {

void EmitResolved(YAML::Emitter& e, const YAML::Node& n, const std::string& path,
                  const std::set<std::string>& fallbacks) {
  if (n.IsMap()) {
    e << YAML::BeginMap;
    for (const auto& kv : n) {
      if (!kv.second.IsDefined()) continue;
      const std::string key = kv.first.Scalar();
      const std::string p = path.empty() ? key : path + "." + key;
      e << YAML::Key << key << YAML::Value;
      EmitResolved(e, kv.second, p, fallbacks);
      if (fallbacks.count(p)) e << YAML::Comment("code default");
    }
    e << YAML::EndMap;
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (const auto& x : n) scalars = scalars && x.IsScalar();
    if (scalars) {
      e << YAML::Flow << YAML::BeginSeq;
      for (const auto& x : n) e << x.Scalar();
    } else {
      e << YAML::BeginSeq;
      for (size_t i = 0; i < n.size(); ++i)
        EmitResolved(e, n[i], fmt::format("{}[{}]", path, i), fallbacks);
    }
    e << YAML::EndSeq;
  } else if (n.IsScalar()) {
    e << n.Scalar();
  } else {
    e << YAML::Null;
  }
}

}  // namespace

std::string Node::ResolvedYaml() const {
  YAML::Emitter e;
  EmitResolved(e, doc_->resolved, "", doc_->fallback_keys);
  return std::string(e.c_str()) + "\n";
}

}  // namespace hils::config
