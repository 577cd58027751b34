// Typed, line-numbered access to YAML configuration (scenarios, register maps, I/O bindings).
//
// Every read names its key and checks its type and range; Finish() refuses keys nobody read.
// All errors are ConfigError with the message "file:line: key.path: message", so a user sees
// exactly where a scenario or map is wrong. Nothing is written before a file loads cleanly.
//
// Inheritance: a file may start with `base: other.yaml` (relative to the including file; chains
// allowed, a cycle or a missing file is "file:line: base: message"). The file is merged onto its
// resolved base: mappings merge key by key, recursively; scalars and lists replace; `key: ~` (null)
// deletes an inherited key. Every key keeps the file and line it was written in, so an error names
// the overlay for a key the overlay wrote and the base for a key it inherited.
//
// Tracing: every accessor records the value it returned into a resolved document (values from the
// files as written, code defaults as formatted), and an accessor with a `fallback` argument whose
// key is absent records a Fallback, so a caller can list every value that came from code.
#pragma once

#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace hils::config {

/// A configuration error; what() reads "file:line: key: message".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value an accessor took from its `fallback` argument because the key was absent.
struct Fallback {
  std::string key;    ///< dotted path, e.g. "manifold.drag_coeff_z"
  std::string value;  ///< the value as it would be written in the file
  std::string where;  ///< "file:line" of the mapping the key is missing from
};

/// A value set over a file by code (`hils sweep`): `key` is a dotted path ("sea.hs_m"), `value`
/// what the file would hold there, and file:line where it was written (the sweep spec), so an
/// error about it names that place.
struct Override {
  std::string key;
  YAML::Node value;
  std::string file;
  int line = 0;
};

struct Document;  // state shared by every Node of one loaded file and its bases

/// A YAML mapping (or list element) with its file, line and dotted key path.
class Node {
 public:
  /// Parses `path` and its `base:` chain; a syntax error or a non-mapping root is a ConfigError.
  static Node LoadFile(const std::string& path);
  /// Parses `path` alone: `base` is a key like any other (a sweep spec names its scenario so).
  static Node LoadFileAsIs(const std::string& path);
  /// Parses YAML text (tests); `name` stands in for the file name in errors, and a `base:` is
  /// taken relative to its folder.
  static Node LoadString(const std::string& text, const std::string& name = "<string>");
  /// Parses `path` and its `base:` chain and merges `overrides` onto it as an overlay written in
  /// `overlay_file` (the `base:` rules: mappings merge, scalars and lists replace); files() then
  /// starts with `overlay_file`. Two overrides of one key are a ConfigError at the second.
  static Node LoadFileWithOverrides(const std::string& path, const std::vector<Override>& overrides,
                                    const std::string& overlay_file);

  bool Has(const std::string& key) const;

  /// Required number within [min, max].
  double Number(const std::string& key, double min, double max) const;
  /// Optional number within [min, max]; `fallback` when absent.
  double Number(const std::string& key, double min, double max, double fallback) const;
  /// Required integer within [min, max].
  long long Integer(const std::string& key, long long min, long long max) const;
  long long Integer(const std::string& key, long long min, long long max, long long fallback) const;
  bool Bool(const std::string& key) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string Choice(const std::string& key, std::initializer_list<const char*> choices) const;
  std::string Choice(const std::string& key, std::initializer_list<const char*> choices,
                     const std::string& fallback) const;
  /// A list of numbers, each within [min, max]; its length within [min_len, max_len].
  std::vector<double> Numbers(const std::string& key, double min, double max, size_t min_len = 0,
                              size_t max_len = static_cast<size_t>(-1)) const;
  /// The same, `fallback` when absent.
  std::vector<double> Numbers(const std::string& key, double min, double max, size_t min_len,
                              size_t max_len, const std::vector<double>& fallback) const;
  /// A file path: a relative one is taken from the folder of the file the key is written in
  /// (an overlay's or a base's). The resolved document records the path as returned.
  std::string Path(const std::string& key) const;

  /// An optional list of strings (absent: empty).
  std::vector<std::string> Strings(const std::string& key) const;

  /// Required child mapping.
  Node Child(const std::string& key) const;
  std::optional<Node> OptionalChild(const std::string& key) const;
  /// Optional child mapping whose keys all have fallbacks: when absent, an empty mapping, so
  /// every read inside takes (and records) its fallback.
  Node Section(const std::string& key) const;
  /// Required list of mappings.
  std::vector<Node> List(const std::string& key) const;

  /// Throws for the first key of this mapping that no accessor touched.
  void Finish() const;
  /// The same, with `hint` after "unknown key: " (e.g. the keys or names that are known).
  void Finish(const std::string& hint) const;
  /// Adds a message for every key no accessor touched to `errors`; *ok = false if any.
  void Finish(std::vector<std::string>* errors, bool* ok) const;

  /// An error at this node: "file:line: path: message".
  [[noreturn]] void Fail(const std::string& message) const;
  /// An error at `key` of this node (its own line when present).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  /// The file this mapping was written in (for a merged mapping, the overlay's).
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& path() const { return path_; }
  const YAML::Node& yaml() const { return node_; }
  /// The file `key` is written in; this mapping's file when absent.
  std::string FileOf(const std::string& key) const;

  /// The files of this document: the one loaded first, then its bases in order.
  const std::vector<std::string>& files() const;
  /// Every fallback taken so far by any Node of this document, in the order taken.
  const std::vector<Fallback>& fallbacks() const;
  /// The merged document as written (after `base:`), as YAML.
  std::string MergedYaml() const;
  /// Everything the accessors of this document returned so far, as YAML: a complete file for
  /// the reader that ran. Values from code defaults carry the comment `# code default`.
  std::string ResolvedYaml() const;

 private:
  Node(YAML::Node node, std::shared_ptr<Document> doc, std::string path, YAML::Node out,
       std::string file, int line);
  YAML::Node Get(const std::string& key) const;  // marks key used; undefined if absent
  std::string KeyPath(const std::string& key) const;
  int LineOf(const YAML::Node& n) const;
  std::string FileOfNode(const YAML::Node& n) const;
  void Record(const std::string& key, const YAML::Node& value) const;
  void RecordFallback(const std::string& key, const std::string& text) const;
  YAML::Node OutChild(const std::string& key, YAML::NodeType::value type) const;
  static Node FromDocument(std::shared_ptr<Document> doc);
  [[noreturn]] void FailAt(const YAML::Node& n, const std::string& key,
                           const std::string& message) const;
  double ParseNumber(const YAML::Node& n, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  int line_ = 0;
  std::shared_ptr<std::set<std::string>> used_;
  std::shared_ptr<Document> doc_;
  YAML::Node out_;  // this mapping's place in the resolved document
};

}  // namespace hils::config
