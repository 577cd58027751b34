// Runs every tests/plc_emulator/golden/*.st program and compares its variables with the
// hand-derived *.json next to it; renders every errors/*.st diagnostic (compile error or runtime
// fault) and compares it byte for byte with the *.err snapshot.
//
// First line of each .st:  // golden: program=NAME cycles=N [cycle_ms=M] [tolerance=T]
// [set=VAR=VAL] The expected JSON may list a subset of the variables; every listed value must match
// (numbers exactly unless tolerance=T gives a relative+absolute tolerance).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "plc_emulator/st/engine.h"

namespace hils::plc {
namespace {

namespace fs = std::filesystem;

const fs::path kGoldenDir = fs::path(HILS_SOURCE_DIR) / "tests/plc_emulator/golden";

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- minimal JSON (objects, arrays, strings, numbers, true/false/null) ----
struct Json {
  // Defaulted after the class: clang with libstdc++ refuses the implicit special members of a
  // type holding vector<pair<string, Json>> (as config/loader/json_reader.h says).
  Json();
  Json(const Json&);
  Json(Json&&) noexcept;
  Json& operator=(const Json&);
  Json& operator=(Json&&) noexcept;
  ~Json();
  enum Kind { kNull, kBool, kNum, kStr, kArr, kObj } kind = kNull;
  bool b = false;
  double num = 0;
  std::string raw;  // number text: integers are compared exactly as text
  std::string str;
  std::vector<Json> arr;
  std::vector<std::pair<std::string, Json>> obj;
};
Json::Json() = default;
Json::Json(const Json&) = default;
Json::Json(Json&&) noexcept = default;
Json& Json::operator=(const Json&) = default;
Json& Json::operator=(Json&&) noexcept = default;
Json::~Json() = default;

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json Parse() {
    Json j = Value();
    Ws();
    if (i_ != s_.size()) throw std::runtime_error("trailing characters at " + std::to_string(i_));
    return j;
  }

 private:
  void Ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  [[noreturn]] void Err(const std::string& m) {
    throw std::runtime_error("JSON: " + m + " at offset " + std::to_string(i_));
  }
  std::string Str() {
    if (s_[i_] != '"') Err("expected string");
    ++i_;
    std::string o;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      o += s_[i_++];
    }
    if (i_ >= s_.size()) Err("unterminated string");
    ++i_;
    return o;
  }
  Json Value() {
    Ws();
    if (i_ >= s_.size()) Err("unexpected end");
    Json j;
    char c = s_[i_];
    if (c == '{') {
      j.kind = Json::kObj;
      ++i_;
      Ws();
      if (s_[i_] == '}') {
        ++i_;
        return j;
      }
      for (;;) {
        Ws();
        std::string k = Str();
        Ws();
        if (s_[i_++] != ':') Err("expected ':'");
        j.obj.emplace_back(k, Value());
        Ws();
        if (s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (s_[i_] == '}') {
          ++i_;
          return j;
        }
        Err("expected ',' or '}'");
      }
    }
    if (c == '[') {
      j.kind = Json::kArr;
      ++i_;
      Ws();
      if (s_[i_] == ']') {
        ++i_;
        return j;
      }
      for (;;) {
        j.arr.push_back(Value());
        Ws();
        if (s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (s_[i_] == ']') {
          ++i_;
          return j;
        }
        Err("expected ',' or ']'");
      }
    }
    if (c == '"') {
      j.kind = Json::kStr;
      j.str = Str();
      return j;
    }
    if (s_.compare(i_, 4, "true") == 0) {
      i_ += 4;
      j.kind = Json::kBool;
      j.b = true;
      return j;
    }
    if (s_.compare(i_, 5, "false") == 0) {
      i_ += 5;
      j.kind = Json::kBool;
      return j;
    }
    if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
      return j;
    }
    size_t b = i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-' ||
                              s_[i_] == '+' || s_[i_] == '.' || s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
    }
    if (b == i_) Err("unexpected character");
    j.kind = Json::kNum;
    j.raw = s_.substr(b, i_ - b);
    j.num = std::stod(j.raw);
    return j;
  }
  const std::string& s_;
  size_t i_ = 0;
};

// Expected must be contained in actual; returns "" or a description of the first mismatch.
std::string Compare(const Json& exp, const Json& act, const std::string& path, double tol) {
  if (exp.kind != act.kind) return path + ": kind differs";
  switch (exp.kind) {
    case Json::kNull:
      return "";
    case Json::kBool:
      return exp.b == act.b ? "" : path + ": expected " + (exp.b ? "true" : "false");
    case Json::kStr:
      return exp.str == act.str ? ""
                                : path + ": expected \"" + exp.str + "\", got \"" + act.str + "\"";
    case Json::kNum: {
      auto is_int = [](const std::string& r) {
        return r.find_first_of(".eE") == std::string::npos;
      };
      if (tol == 0 && is_int(exp.raw) && is_int(act.raw)) {
        return exp.raw == act.raw ? "" : path + ": expected " + exp.raw + ", got " + act.raw;
      }
      bool ok = tol == 0 ? exp.num == act.num
                         : std::fabs(exp.num - act.num) <= tol * (1 + std::fabs(exp.num));
      if (ok) return "";
      std::ostringstream o;
      o.precision(17);
      o << path << ": expected " << exp.num << ", got " << act.num;
      return o.str();
    }
    case Json::kArr: {
      if (exp.arr.size() != act.arr.size()) {
        return path + ": expected " + std::to_string(exp.arr.size()) + " elements, got " +
               std::to_string(act.arr.size());
      }
      for (size_t i = 0; i < exp.arr.size(); ++i) {
        std::string r = Compare(exp.arr[i], act.arr[i], path + "[" + std::to_string(i) + "]", tol);
        if (!r.empty()) return r;
      }
      return "";
    }
    case Json::kObj: {
      for (const auto& [k, v] : exp.obj) {
        const Json* a = nullptr;
        for (const auto& [ak, av] : act.obj) {
          if (ak == k) a = &av;
        }
        if (!a) return path + "." + k + ": missing in output";
        std::string r = Compare(v, *a, path + "." + k, tol);
        if (!r.empty()) return r;
      }
      return "";
    }
  }
  return "";
}

struct Header {
  std::string program;
  long cycles = 1;
  double cycle_ms = 10;
  double tolerance = 0;
  std::vector<std::pair<std::string, std::string>> sets;
};

Header ParseHeader(const std::string& text, const std::string& file) {
  Header h;
  std::string first = text.substr(0, text.find('\n'));
  const std::string tag = "// golden:";
  if (first.rfind(tag, 0) != 0)
    throw std::runtime_error(file + ": first line must start with '// golden:'");
  std::istringstream in(first.substr(tag.size()));
  std::string kv;
  while (in >> kv) {
    size_t eq = kv.find('=');
    std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    if (k == "program") {
      h.program = v;
    } else if (k == "cycles") {
      h.cycles = std::stol(v);
    } else if (k == "cycle_ms") {
      h.cycle_ms = std::stod(v);
    } else if (k == "tolerance") {
      h.tolerance = std::stod(v);
    } else if (k == "set") {
      size_t e2 = v.find('=');
      h.sets.emplace_back(v.substr(0, e2), v.substr(e2 + 1));
    } else {
      throw std::runtime_error(file + ": unknown header key " + k);
    }
  }
  return h;
}

Value ParseSetValue(const std::string& s) {
  if (s == "TRUE") return true;
  if (s == "FALSE") return false;
  try {
    size_t n;
    long long v = std::stoll(s, &n);
    if (n == s.size()) return static_cast<int64_t>(v);
    double d = std::stod(s, &n);
    if (n == s.size()) return d;
  } catch (...) {
  }
  return s;
}

std::vector<std::string> ListSt(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".st")
      out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string ParamName(const testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

class GoldenTest : public testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, MatchesExpectedJson) {
  const fs::path st = kGoldenDir / GetParam();
  const std::string text = ReadAll(st);
  const Header h = ParseHeader(text, GetParam());
  const fs::path json_path = fs::path(st).replace_extension(".json");
  ASSERT_TRUE(fs::exists(json_path)) << "missing " << json_path;
  std::shared_ptr<const CompiledProgram> prog;
  try {
    prog = Compile({SourceFile{GetParam(), text}}, h.program);
  } catch (const CompileError& e) {
    FAIL() << e.what();
  }
  ProgramInstance inst(prog);
  for (const auto& [k, v] : h.sets) ASSERT_TRUE(inst.Set(k, ParseSetValue(v))) << k;
  const int64_t cycle_ns = static_cast<int64_t>(std::llround(h.cycle_ms * 1e6));
  for (long i = 0; i < h.cycles; ++i) {
    ASSERT_TRUE(inst.Scan(i * cycle_ns)) << inst.fault()->Render();
  }
  const std::string out = inst.ToJson();
  Json actual, expected;
  ASSERT_NO_THROW(actual = JsonParser(out).Parse()) << out;
  ASSERT_NO_THROW(expected = JsonParser(ReadAll(json_path)).Parse());
  ASSERT_EQ(expected.kind, Json::kObj);
  ASSERT_FALSE(expected.obj.empty());
  EXPECT_EQ(Compare(expected, actual, GetParam(), h.tolerance), "") << "engine output:\n" << out;
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenTest, testing::ValuesIn(ListSt(kGoldenDir)), ParamName);

class DiagnosticSnapshotTest : public testing::TestWithParam<std::string> {};

// Compile errors: all diagnostics rendered. Runtime faults: the fault diagnostic after the
// program has been scanned `cycles` times (it must fault, and the instance must stay in STOP).
TEST_P(DiagnosticSnapshotTest, MatchesSnapshot) {
  const fs::path dir = kGoldenDir / "errors";
  const std::string text = ReadAll(dir / GetParam());
  const Header h = ParseHeader(text, GetParam());
  const fs::path err_path = (dir / GetParam()).replace_extension(".err");
  ASSERT_TRUE(fs::exists(err_path) || std::getenv("HILS_UPDATE_SNAPSHOTS"))
      << "missing " << err_path;
  std::string rendered;
  try {
    auto prog = Compile({SourceFile{GetParam(), text}}, h.program);
    ProgramInstance inst(prog);
    bool faulted = false;
    for (long i = 0; i < h.cycles && !faulted; ++i) faulted = !inst.Scan(i * 10'000'000);
    ASSERT_TRUE(faulted) << "program neither failed to compile nor faulted";
    ASSERT_TRUE(inst.stopped());
    EXPECT_FALSE(inst.Scan(0)) << "a stopped PLC must not scan";
    rendered = inst.fault()->Render();
  } catch (const CompileError& e) {
    for (const Diagnostic& d : e.diagnostics()) rendered += d.Render();
  }
  if (std::getenv("HILS_UPDATE_SNAPSHOTS")) {  // regenerate, then review the diff by eye
    std::ofstream(err_path, std::ios::binary) << rendered;
  }
  EXPECT_EQ(rendered, ReadAll(err_path));
}

INSTANTIATE_TEST_SUITE_P(Errors, DiagnosticSnapshotTest,
                         testing::ValuesIn(ListSt(kGoldenDir / "errors")), ParamName);

}  // namespace
}  // namespace hils::plc
