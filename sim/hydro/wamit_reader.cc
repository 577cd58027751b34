#include "sim/hydro/wamit_reader.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace hils::sim::hydro {
namespace {

constexpr double kPi = std::numbers::pi;

struct Lines {
  std::string path;
  std::vector<std::string> text;
};

Lines SplitLines(const WamitText& file) {
  std::istringstream in(file.text);
  Lines l{file.name, {}};
  std::string s;
  while (std::getline(in, s)) l.text.push_back(s);
  return l;
}

WamitText ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return {path, std::move(ss).str()};
}

[[noreturn]] void Bad(const Lines& f, size_t i, const std::string& msg) {
  throw std::runtime_error(fmt::format("{}:{}: {}", f.path, i + 1, msg));
}

// The numbers a line starts with (a word that is not a number ends them: a trailing comment).
// WAMIT writes finite numbers only: "nan", "inf" (which strtod reads) are refused with the line.
std::vector<double> Numbers(const Lines& f, size_t line_index) {
  std::istringstream ss(f.text[line_index]);
  std::vector<double> v;
  std::string tok;
  while (ss >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str()) break;  // trailing comment
    if (!std::isfinite(x)) Bad(f, line_index, fmt::format("'{}' is not a finite number", tok));
    v.push_back(x);
  }
  return v;
}

// A mode index I or J (1..6, an integer), as the 0-based index of a 6x6 matrix or 6-vector.
int Mode(const Lines& f, size_t line_index, double x, const char* format) {
  if (!(x >= 1 && x <= 6) || x != std::floor(x)) {
    Bad(f, line_index, fmt::format("expected '{}' with a mode 1..6, got {}", format, x));
  }
  return static_cast<int>(x) - 1;
}

// Exponent k of L for a 6x6 coefficient (A, B use 3/4/5; C uses 2/3/4 = one less).
int LenExp(int i, int j) { return 3 + (i >= 3 ? 1 : 0) + (j >= 3 ? 1 : 0); }

double ParsePeriodToOmega(double per) {
  if (per < 0) return 0.0;
  if (per == 0) return std::numeric_limits<double>::infinity();
  return 2.0 * kPi / per;
}

double AfterKey(const Lines& f, const std::string& key, int which) {
  for (size_t i = 0; i < f.text.size(); ++i) {
    const auto pos = f.text[i].find(key);
    if (pos == std::string::npos) continue;
    std::string rest = f.text[i].substr(pos + key.size());
    const auto colon = rest.find(':');
    if (colon != std::string::npos) rest = rest.substr(colon + 1);
    std::istringstream ss(rest);
    double x = 0;
    for (int k = 0; k <= which; ++k) {
      if (!(ss >> x)) Bad(f, i, "cannot read a number after '" + key + "'");
    }
    return x;
  }
  throw std::runtime_error(fmt::format("{}: '{}' not found", f.path, key));
}

}  // namespace

HydroDatabase LoadWamit(const std::string& base, double water_density_kg_m3) {
  WamitFiles files;
  files.gdf = ReadText(base + ".gdf");
  files.out = ReadText(base + ".out");
  files.frc = ReadText(base + ".frc");
  files.hst = ReadText(base + ".hst");
  files.f1 = ReadText(base + ".1");
  files.f3 = ReadText(base + ".3");
  HydroDatabase db = ParseWamit(files, water_density_kg_m3);
  db.source = "wamit:" + base;
  return db;
}

HydroDatabase ParseWamit(const WamitFiles& files, double water_density_kg_m3) {
  HydroDatabase db;
  db.source = "wamit:" + files.gdf.name;
  db.water_density_kg_m3 = water_density_kg_m3;

  // .gdf: ULEN GRAV on line 2, ISX ISY on line 3.
  const Lines gdf = SplitLines(files.gdf);
  if (gdf.text.size() < 3) Bad(gdf, 0, "too short for a WAMIT GDF header");
  const auto ug = Numbers(gdf, 1);
  const auto sym = Numbers(gdf, 2);
  if (ug.size() < 2 || sym.size() < 2) Bad(gdf, 1, "expected 'ULEN GRAV' and 'ISX ISY'");
  if (!(ug[0] > 0) || !(ug[1] > 0)) Bad(gdf, 1, "ULEN and GRAV must be positive");
  const double L = ug[0];
  db.gravity_mps2 = ug[1];
  const bool sym_y = sym[1] != 0;
  const double rho = water_density_kg_m3, g = db.gravity_mps2;

  // .out: volume and centre of buoyancy.
  const Lines out = SplitLines(files.out);
  db.volume_m3 = AfterKey(out, "Volumes (VOLX,VOLY,VOLZ)", 2);
  db.p_OB = {AfterKey(out, "Center of Buoyancy (Xb,Yb,Zb)", 0),
             AfterKey(out, "Center of Buoyancy (Xb,Yb,Zb)", 1),
             AfterKey(out, "Center of Buoyancy (Xb,Yb,Zb)", 2)};

  // .frc alternative form 1: header, IOPTN, VCG, XPRDCT (3 lines).
  const Lines frc = SplitLines(files.frc);
  if (frc.text.size() < 6) Bad(frc, 0, "too short for a WAMIT FRC (alternative form 1)");
  const auto vcg = Numbers(frc, 2);
  if (vcg.size() != 1) Bad(frc, 2, "expected VCG (alternative form 1 only is supported)");
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    const auto row = Numbers(frc, 3 + i);
    if (row.size() < 3) Bad(frc, 3 + i, "expected 3 radii of gyration");
    for (int j = 0; j < 3; ++j) r(i, j) = row[j];
  }
  const double mass = rho * db.volume_m3;
  db.p_OG = {db.p_OB.x(), db.p_OB.y(), vcg[0]};
  Eigen::Matrix3d i_o;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) i_o(i, j) = mass * r(i, j) * std::abs(r(i, j));
  Eigen::Matrix3d s;
  s << 0, -db.p_OG.z(), db.p_OG.y(), db.p_OG.z(), 0, -db.p_OG.x(), -db.p_OG.y(), db.p_OG.x(), 0;
  db.m_rb = RigidBodyMassMatrix(mass, db.p_OG, i_o + mass * s * s);

  // .hst -> full restoring -> waterplane part.
  const Lines hst = SplitLines(files.hst);
  Matrix6d c_full = Matrix6d::Zero();
  for (size_t i = 0; i < hst.text.size(); ++i) {
    const auto v = Numbers(hst, i);
    if (v.empty()) continue;
    if (v.size() < 3) Bad(hst, i, "expected 'I J C'");
    const int a = Mode(hst, i, v[0], "I J C"), b = Mode(hst, i, v[1], "I J C");
    c_full(a, b) = v[2] * rho * g * std::pow(L, LenExp(a, b) - 1);
  }
  db.c_waterplane =
      c_full - GravityBuoyancyRestoring(rho * g * db.volume_m3, db.p_OB, mass * g, db.p_OG);

  // .1: added mass and damping.
  const Lines f1 = SplitLines(files.f1);
  std::map<double, std::pair<Matrix6d, Matrix6d>> rad;  // omega -> (A, B)
  for (size_t i = 0; i < f1.text.size(); ++i) {
    const auto v = Numbers(f1, i);
    if (v.empty()) continue;
    if (v.size() < 4) Bad(f1, i, "expected 'PER I J A [B]'");
    const double w = ParsePeriodToOmega(v[0]);
    const int a = Mode(f1, i, v[1], "PER I J A [B]"), b = Mode(f1, i, v[2], "PER I J A [B]");
    const double scale = rho * std::pow(L, LenExp(a, b));
    if (w == 0.0) {
      db.a_zero(a, b) = v[3] * scale;
      db.has_a_zero = true;
    } else if (std::isinf(w)) {
      db.a_inf(a, b) = v[3] * scale;
    } else {
      if (v.size() < 5) Bad(f1, i, "expected damping at a finite period");
      auto& e = rad.try_emplace(w, Matrix6d::Zero(), Matrix6d::Zero()).first->second;
      e.first(a, b) = v[3] * scale;
      e.second(a, b) = v[4] * scale * w;
    }
  }
  for (const auto& [w, ab] : rad) {
    db.omega_rad_s.push_back(w);
    db.added_mass.push_back(ab.first);
    db.damping.push_back(ab.second);
  }
  if (db.omega_rad_s.empty()) Bad(f1, 0, "no finite-period records");

  // .3: excitation.
  const Lines f3 = SplitLines(files.f3);
  std::map<double, std::map<double, Vector6cd>> exc;  // heading_deg -> omega -> X
  for (size_t i = 0; i < f3.text.size(); ++i) {
    const auto v = Numbers(f3, i);
    if (v.empty()) continue;
    if (v.size() < 7 || v[0] <= 0) Bad(f3, i, "expected 'PER BETA I Mod Pha Re Im'");
    const double w = 2.0 * kPi / v[0];
    const int m = Mode(f3, i, v[2], "PER BETA I Mod Pha Re Im");
    const double scale = rho * g * std::pow(L, m < 3 ? 2 : 3);
    auto& x = exc[v[1]].try_emplace(w, Vector6cd::Zero()).first->second;
    x(m) = std::complex<double>(v[5], v[6]) * scale;
  }
  std::map<double, std::vector<Vector6cd>> by_heading;  // heading_rad -> per omega
  for (const auto& [beta_deg, per_w] : exc) {
    std::vector<Vector6cd> xs;
    for (double w : db.omega_rad_s) {
      const auto it = per_w.find(w);
      if (it == per_w.end())
        throw std::runtime_error(fmt::format("{}: heading {} lacks the period {} of the .1 file",
                                             f3.path, beta_deg, 2 * kPi / w));
      xs.push_back(it->second);
    }
    double b = std::fmod(beta_deg, 360.0);
    if (b < 0) b += 360.0;
    by_heading[b * kPi / 180.0] = xs;
  }
  if (sym_y && !by_heading.empty() && by_heading.rbegin()->first <= kPi + 1e-9) {
    const double sign[6] = {1, -1, 1, -1, 1, -1};
    std::map<double, std::vector<Vector6cd>> mirrored;
    for (const auto& [beta, xs] : by_heading) {
      const double mb = 2.0 * kPi - beta;
      if (beta < 1e-9 || std::abs(mb - kPi) < 1e-9 || by_heading.count(mb)) continue;
      std::vector<Vector6cd> ms = xs;
      for (auto& x : ms)
        for (int m = 0; m < 6; ++m) x(m) *= sign[m];
      mirrored[mb] = ms;
    }
    by_heading.insert(mirrored.begin(), mirrored.end());
  }
  for (const auto& [beta, xs] : by_heading) {
    db.heading_rad.push_back(beta);
    db.excitation.push_back(xs);
  }
  if (db.heading_rad.empty()) Bad(f3, 0, "no excitation records");
  return db;
}

WamitRaoTable LoadWamitRao(const std::string& path, double ulen_m) {
  return ParseWamitRao(ReadText(path), ulen_m);
}

WamitRaoTable ParseWamitRao(const WamitText& file, double ulen_m) {
  const Lines f = SplitLines(file);
  WamitRaoTable t;
  for (size_t i = 0; i < f.text.size(); ++i) {
    const auto v = Numbers(f, i);
    if (v.empty()) continue;
    if (v.size() < 7) Bad(f, i, "expected 'PER BETA I Mod Pha Re Im'");
    const int m = Mode(f, i, v[2], "PER BETA I Mod Pha Re Im");
    auto& x = t.values.try_emplace({v[0], v[1]}, Vector6cd::Zero()).first->second;
    x(m) = std::complex<double>(v[5], v[6]) / (m < 3 ? 1.0 : ulen_m);
  }
  return t;
}

}  // namespace hils::sim::hydro
