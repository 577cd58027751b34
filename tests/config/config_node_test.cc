#include "config/loader/config_node.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hils::config {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNodeTest, ReadsTypedValues) {
  Node n = Node::LoadString("a: 1.5\nb: {c: 3}\nd: [1, 2]\ne: true\n", "x.yaml");
  EXPECT_DOUBLE_EQ(n.Number("a", 0, 2), 1.5);
  EXPECT_EQ(n.Child("b").Integer("c", 0, 5), 3);
  EXPECT_EQ(n.Numbers("d", 0, 9).size(), 2u);
  EXPECT_TRUE(n.Bool("e"));
  EXPECT_NO_THROW(n.Finish());
}

TEST(ConfigNodeTest, NonNumberNamesFileLineAndKey) {
  Node n = Node::LoadString("wave:\n  height_m: 1\n  heading_deg: abc\n", "case_1-3.yaml");
  const std::string err = ErrorOf([&] { n.Child("wave").Number("heading_deg", -360, 360); });
  EXPECT_EQ(err, "case_1-3.yaml:3: wave.heading_deg: expected a number, got \"abc\"");
}

TEST(ConfigNodeTest, OutOfRangeAndMissingAndUnknown) {
  Node n = Node::LoadString("a: 5\nb:\n  x: 1\n  typo: 2\n", "f.yaml");
  EXPECT_THAT(ErrorOf([&] { n.Number("a", 0, 1); }), HasSubstr("f.yaml:1: a: 5 is out of range"));
  EXPECT_THAT(ErrorOf([&] { n.Number("zz", 0, 1); }), HasSubstr("zz: missing value"));
  Node b = n.Child("b");
  b.Number("x", 0, 2);
  EXPECT_EQ(ErrorOf([&] { b.Finish(); }), "f.yaml:4: b.typo: unknown key");
}

// A list or mapping as a key (regmap_fuzz found it: `{[a, b]}` in a map entry) is a ConfigError
// from both Finish overloads, not a YAML::TypedBadConversion thrown past the loader.
TEST(ConfigNodeTest, AListAsAKeyIsAConfigError) {
  Node n = Node::LoadString("a: 1\nb: {x: 1, [p, q]: 2}\n", "f.yaml");
  Node b = n.Child("b");
  b.Number("x", 0, 2);
  EXPECT_THAT(ErrorOf([&] { b.Finish(); }), HasSubstr("f.yaml:2: b.?: a key must be a name"));
  std::vector<std::string> errors;
  bool ok = true;
  b.Finish(&errors, &ok);
  EXPECT_FALSE(ok);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("a key must be a name"));
}

TEST(ConfigNodeTest, AKeyGivenTwiceIsRefusedWithBothLines) {
  // YAML's parser would keep one of them silently, and the other would never be checked.
  EXPECT_EQ(ErrorOf([] {
              Node::LoadString("sensors:\n  tip_heave: {noise_std: 0.02, noise_std: -5}\n",
                               "d.yaml");
            }),
            "d.yaml:2: sensors.tip_heave.noise_std: given twice (first on line 2); keep one");
  EXPECT_EQ(ErrorOf([] { Node::LoadString("a: 1\nb: 2\na: 3\n", "d.yaml"); }),
            "d.yaml:3: a: given twice (first on line 1); keep one");
  EXPECT_EQ(ErrorOf([] { Node::LoadString("faults:\n  - {at_s: 1, at_s: 2}\n", "d.yaml"); }),
            "d.yaml:2: faults.at_s: given twice (first on line 2); keep one");
  EXPECT_NO_THROW(Node::LoadString("a: {x: 1}\nb: {x: 1}\n", "d.yaml"));  // other mappings
}

TEST(ConfigNodeTest, SyntaxErrorHasLine) {
  EXPECT_THAT(ErrorOf([] { Node::LoadString("a: 1\nb: [1, 2\n", "s.yaml"); }),
              HasSubstr("s.yaml:"));
}

// ---- base: inheritance, fallbacks and the resolved document (issue 12) ----

// A fresh folder per test for files that include each other.
std::string Dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(testing::TempDir()) / ("cfg_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

const char* kBase =
    "name: base\n"                             // 1
    "vessel:\n"                                // 2
    "  draft_m: 6.0\n"                         // 3
    "  kg_m: 6.2\n"                            // 4
    "  hull: {length_m: 85.25, beam_m: 18}\n"  // 5
    "crane:\n"                                 // 6
    "  pedestal_base_m: [-25, -6.5, 1.4]\n"    // 7
    "  slew_deg: -90\n";                       // 8

TEST(ConfigNodeBaseTest, MappingsMergeKeyByKeyScalarsAndListsReplace) {
  const std::string d = Dir("merge");
  Write(d, "base.yaml", kBase);
  const std::string over = Write(d, "over.yaml",
                                 "base: base.yaml\n"
                                 "name: over\n"
                                 "vessel:\n"
                                 "  kg_m: 6.5\n"
                                 "  hull: {beam_m: 20}\n"
                                 "crane:\n"
                                 "  pedestal_base_m: [-20, 6.5]\n");
  const Node n = Node::LoadFile(over);
  EXPECT_EQ(n.String("name"), "over");
  const Node v = n.Child("vessel");
  EXPECT_EQ(v.Number("draft_m", 0, 10), 6.0);  // inherited
  EXPECT_EQ(v.Number("kg_m", 0, 10), 6.5);     // replaced
  const Node hull = v.Child("hull");
  EXPECT_EQ(hull.Number("length_m", 0, 100), 85.25);  // nested mapping merged, not replaced
  EXPECT_EQ(hull.Number("beam_m", 0, 100), 20.0);
  const Node c = n.Child("crane");
  EXPECT_EQ(c.Numbers("pedestal_base_m", -100, 100), (std::vector<double>{-20, 6.5}));  // list
  EXPECT_EQ(c.Number("slew_deg", -360, 360), -90.0);
  EXPECT_FALSE(n.Has("base"));  // the link is not a key of the merged document
  EXPECT_NO_THROW(n.Finish());
  EXPECT_EQ(n.files(), (std::vector<std::string>{over, d + "/base.yaml"}));
}

TEST(ConfigNodeBaseTest, ErrorsNameTheFileAndLineTheKeyWasWrittenIn) {
  const std::string d = Dir("lines");
  Write(d, "base.yaml", kBase);
  const std::string over = Write(d, "over.yaml",
                                 "base: base.yaml\n"    // 1
                                 "vessel:\n"            // 2
                                 "  kg_m: abc\n"        // 3
                                 "  drfat_m: 6\n"       // 4: a typo: not in the base either
                                 "crane:\n"             // 5
                                 "  slew_deg: 720\n");  // 6
  const Node n = Node::LoadFile(over);
  const Node v = n.Child("vessel");
  EXPECT_EQ(ErrorOf([&] { v.Number("kg_m", 0, 10); }),
            over + ":3: vessel.kg_m: expected a number, got \"abc\"");
  // Inherited key: the base's line.
  EXPECT_EQ(ErrorOf([&] { v.Number("draft_m", 7, 10); }),
            d + "/base.yaml:3: vessel.draft_m: 6 is out of range [7, 10]");
  v.Child("hull");
  // An override key the base does not have still goes through the reader's Finish().
  EXPECT_EQ(ErrorOf([&] { v.Finish(); }), over + ":4: vessel.drfat_m: unknown key");
  const Node c = n.Child("crane");
  EXPECT_EQ(ErrorOf([&] { c.Number("slew_deg", -360, 360); }),
            over + ":6: crane.slew_deg: 720 is out of range [-360, 360]");
  EXPECT_THAT(ErrorOf([&] { c.Fail("pedestal_base_m", "off the hull"); }),
              HasSubstr("base.yaml:7: crane.pedestal_base_m: off the hull"));
}

TEST(ConfigNodeBaseTest, ChainsAndNullDeletesAnInheritedKey) {
  const std::string d = Dir("chain");
  Write(d, "a.yaml", "x: 1\ny: 2\nsec: {p: 1, q: 2}\n");
  Write(d, "sub/b.yaml", "base: ../a.yaml\ny: 3\nsec: {q: ~}\n");
  const std::string c = Write(d, "c.yaml", "base: sub/b.yaml\nz: 4\n");
  const Node n = Node::LoadFile(c);
  EXPECT_EQ(n.Integer("x", 0, 9), 1);
  EXPECT_EQ(n.Integer("y", 0, 9), 3);
  EXPECT_EQ(n.Integer("z", 0, 9), 4);
  const Node sec = n.Child("sec");
  EXPECT_EQ(sec.Integer("p", 0, 9), 1);
  EXPECT_FALSE(sec.Has("q"));
  EXPECT_NO_THROW(sec.Finish());  // the deleted key is gone, not an unread key
  EXPECT_EQ(n.files().size(), 3u);
  EXPECT_THAT(n.MergedYaml(), HasSubstr("z: 4"));
  EXPECT_THAT(n.MergedYaml(), Not(HasSubstr("base")));
}

TEST(ConfigNodeBaseTest, CycleAndMissingFileAreErrorsAtTheBaseKey) {
  const std::string d = Dir("cycle");
  const std::string a = Write(d, "a.yaml", "x: 1\nbase: b.yaml\n");
  Write(d, "b.yaml", "base: a.yaml\n");
  EXPECT_THAT(ErrorOf([&] { Node::LoadFile(a); }),
              HasSubstr("b.yaml:1: base: circular inheritance: a.yaml -> b.yaml -> a.yaml"));
  const std::string self = Write(d, "self.yaml", "base: self.yaml\n");
  EXPECT_THAT(ErrorOf([&] { Node::LoadFile(self); }),
              HasSubstr("self.yaml:1: base: circular inheritance: self.yaml -> self.yaml"));
  const std::string m = Write(d, "m.yaml", "x: 1\n\nbase: nowhere.yaml\n");
  EXPECT_EQ(ErrorOf([&] { Node::LoadFile(m); }),
            m + ":3: base: cannot open file \"" + d + "/nowhere.yaml\"");
  const std::string l = Write(d, "l.yaml", "base: [a.yaml]\n");
  EXPECT_EQ(ErrorOf([&] { Node::LoadFile(l); }), l + ":1: base: expected a file name");
  // A broken base reports its own file and line.
  Write(d, "bad.yaml", "x: [1, 2\n");
  const std::string o = Write(d, "o.yaml", "base: bad.yaml\n");
  EXPECT_THAT(ErrorOf([&] { Node::LoadFile(o); }), HasSubstr("bad.yaml:"));
}

TEST(ConfigNodeFallbackTest, AFallbackTakenIsRecordedWithItsKeyAndValue) {
  const Node n = Node::LoadString("a: 1\nsec: {x: 2}\n", "f.yaml");
  n.Number("a", 0, 9, 5.0);  // present: no fallback
  EXPECT_TRUE(n.fallbacks().empty());
  n.Number("b", 0, 9, 2.5);
  const Node sec = n.Child("sec");
  sec.Integer("y", 0, 9, 7);
  sec.Bool("on", true);
  sec.String("s", "text");
  sec.Choice("c", {"p", "q"}, "q");
  n.Numbers("v", -9, 9, 3, 3, {1.0, -2.0, 0.5});
  const Node absent = n.Section("missing");
  absent.Number("z", 0, 1e9, 304.5);
  ASSERT_EQ(n.fallbacks().size(), 7u);
  EXPECT_EQ(n.fallbacks()[0].key, "b");
  EXPECT_EQ(n.fallbacks()[0].value, "2.5");
  EXPECT_EQ(n.fallbacks()[0].where, "f.yaml:1");
  EXPECT_EQ(n.fallbacks()[1].key, "sec.y");
  EXPECT_EQ(n.fallbacks()[2].value, "true");
  EXPECT_EQ(n.fallbacks()[5].value, "[1, -2, 0.5]");
  EXPECT_EQ(n.fallbacks()[6].key, "missing.z");
  EXPECT_NO_THROW(n.Finish());
  EXPECT_NO_THROW(absent.Finish());
}

TEST(ConfigNodeFallbackTest, ResolvedYamlHoldsEveryReadValueAndMarksCodeDefaults) {
  const Node n = Node::LoadString(
      "name: \"x y\"\nsec:\n  a: 1.50\n  list: [1, 2.0]\n  unread: 3\nitems:\n  - {k: 1}\n",
      "f.yaml");
  n.String("name");
  const Node sec = n.Child("sec");
  sec.Number("a", 0, 9);
  sec.Numbers("list", 0, 9);
  sec.Number("b", 0, 9, 0.1);
  for (const Node& it : n.List("items")) {
    it.Integer("k", 0, 9);
    it.Number("d", 0, 9, 0.0);
  }
  const std::string r = n.ResolvedYaml();
  EXPECT_THAT(r, HasSubstr("a: 1.50\n"));  // as written
  EXPECT_THAT(r, HasSubstr("list: [1, 2.0]"));
  EXPECT_THAT(r, HasSubstr("b: 0.1  # code default"));
  EXPECT_THAT(r, HasSubstr("d: 0  # code default"));
  EXPECT_THAT(r, Not(HasSubstr("unread")));
  // The resolved text loads back with the same values, and nothing left to a default.
  const Node back = Node::LoadString(r, "r.yaml");
  EXPECT_EQ(back.String("name"), "x y");
  EXPECT_EQ(back.Child("sec").Number("b", 0, 9, 5.0), 0.1);
  EXPECT_TRUE(back.fallbacks().empty());
}

TEST(ConfigNodeBaseTest, PathIsTakenFromTheFileThatWroteIt) {
  const std::string d = Dir("path");
  Write(d, "hull/base.yaml", "vessel: {wamit_base: data/fpso}\n");
  const std::string over = Write(d, "over.yaml", "base: hull/base.yaml\nvessel: {x: 1}\n");
  const Node n = Node::LoadFile(over);
  const Node v = n.Child("vessel");
  EXPECT_EQ(v.FileOf("wamit_base"), d + "/hull/base.yaml");
  EXPECT_EQ(v.FileOf("x"), over);
  EXPECT_EQ(std::filesystem::path(v.Path("wamit_base")).lexically_normal().string(),
            d + "/hull/data/fpso");
}

TEST(ConfigNodeOverrideTest, OverridesMergeAsAnOverlayEachAtItsOwnLine) {
  const std::string d = ::testing::TempDir() + "/config_node_override";
  std::filesystem::create_directories(d);
  std::ofstream(d + "/base.yaml") << "a: 1\nsea:\n  hs_m: 1.0\n  tp_s: 10\nlist: [1, 2]\n";
  const std::vector<Override> o = {{"sea.hs_m", YAML::Node("2.5"), "spec.yaml", 7},
                                   {"list", YAML::Load("[3]"), "spec.yaml", 8},
                                   {"b.c", YAML::Node("x"), "spec.yaml", 9}};
  const Node n = Node::LoadFileWithOverrides(d + "/base.yaml", o, "spec.yaml");
  EXPECT_EQ(n.files().front(), "spec.yaml");
  EXPECT_EQ(n.Integer("a", 0, 9), 1);
  const Node sea = n.Child("sea");
  EXPECT_EQ(sea.Number("hs_m", 0, 9), 2.5);
  EXPECT_EQ(sea.Number("tp_s", 0, 99), 10.0);  // the base's, beside the override
  EXPECT_EQ(n.Numbers("list", 0, 9), std::vector<double>{3.0});
  EXPECT_EQ(ErrorOf([&] { sea.Number("hs_m", 0, 2); }),
            "spec.yaml:7: sea.hs_m: 2.5 is out of range [0, 2]");
  EXPECT_EQ(ErrorOf([&] { n.Finish(); }), "spec.yaml:9: b: unknown key");
  const std::vector<Override> twice = {{"sea.hs_m", YAML::Node("1"), "spec.yaml", 3},
                                       {"sea.hs_m", YAML::Node("2"), "spec.yaml", 5}};
  EXPECT_EQ(ErrorOf([&] { Node::LoadFileWithOverrides(d + "/base.yaml", twice, "spec.yaml"); }),
            "spec.yaml:5: sea.hs_m: given twice (first on line 3); keep one");
}

TEST(ConfigNodeOverrideTest, LoadFileAsIsKeepsBaseAsAPlainKey) {
  const std::string d = ::testing::TempDir() + "/config_node_as_is";
  std::filesystem::create_directories(d);
  std::ofstream(d + "/spec.yaml") << "base: nowhere.yaml\nx: 1\n";
  const Node n = Node::LoadFileAsIs(d + "/spec.yaml");
  EXPECT_EQ(n.String("base"), "nowhere.yaml");
  EXPECT_EQ(n.files().size(), 1u);
}

}  // namespace
}  // namespace hils::config
