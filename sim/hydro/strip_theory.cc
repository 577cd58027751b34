#include "sim/hydro/strip_theory.h"

#include <cassert>
#include <cmath>
#include <complex>
#include <numbers>

namespace hils::sim::hydro {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kEulerGamma = 0.57721566490153286061;
const cd kI(0.0, 1.0);

// Complex sine integral Si(z) = int_0^z sin t / t dt (power series; |z| stays below ~30 here).
cd SineIntegral(cd z) {
  cd term = z, sum = z;
  const cd z2 = z * z;
  for (int n = 1; n < 400; ++n) {
    term *= -z2 / (2.0 * n * (2.0 * n + 1.0));
    const cd add = term / (2.0 * n + 1.0);
    sum += add;
    if (std::norm(add) < 1e-34 * std::norm(sum)) break;  // |add| < 1e-17 |sum|, no hypot
  }
  return sum;
}

// Complex exponential integral E1(z), |arg z| < pi (series; continued fraction for |z| > 20).
cd ExpIntegralE1(cd z) {
  if (std::abs(z) > 20.0) {
    // Modified Lentz continued fraction E1 = e^{-z} / (z + 1/(1 + 1/(z + 2/(1 + 2/(z + ...))))).
    cd f = z, c = z, d = 0.0;
    for (int n = 1; n < 300; ++n) {
      const double an = static_cast<double>((n + 1) / 2);
      const cd bn = (n % 2 == 1) ? cd(1.0) : z;
      d = bn + an * d;
      c = bn + an / c;
      d = 1.0 / d;
      const cd delta = c * d;
      f *= delta;
      if (std::norm(delta - 1.0) < 1e-32) break;
    }
    return std::exp(-z) / f;
  }
  cd term = 1.0, sum = 0.0;
  for (int n = 1; n < 400; ++n) {
    term *= -z / static_cast<double>(n);
    const cd add = term / static_cast<double>(n);
    sum += add;
    if (std::norm(add) < 1e-34 * std::norm(sum) && n > 5) break;
  }
  return -kEulerGamma - std::log(z) - sum;
}

// Complex potentials of the free-surface source at the origin (y down) and its standing wave.
cd SourceF(cd w, double k) {
  return std::exp(kI * k * w) * (2.0 * kI * SineIntegral(k * w) + ExpIntegralE1(-kI * k * w));
}
cd StandingG(cd w, double k) { return kPi * std::exp(kI * k * w); }

struct Contour {
  std::vector<cd> zeta, w, dw;  // points, physical coordinates, dw/dtheta
  double dtheta = 0.0;
};

// zeta_j^-e for e = 0..max_e on the n contour points zeta_j = e^{i (j + 1/2) pi / n}, which do
// not depend on the section: made once per database, not once per row, mode and frequency.
struct ContourPowers {
  int max_e = 0;
  std::vector<cd> inv;  // inv[j * (max_e + 1) + e]
  cd operator()(int j, int e) const { return inv[j * (max_e + 1) + e]; }
};

ContourPowers MakeContourPowers(int n, int n_mult) {
  ContourPowers p;
  p.max_e = 2 * n_mult + 4;
  p.inv.resize(static_cast<size_t>(n) * (p.max_e + 1));
  const double dtheta = kPi / n;  // as MakeContour, so zeta is the same to the bit
  for (int j = 0; j < n; ++j) {
    const cd z = std::polar(1.0, (j + 0.5) * dtheta);
    for (int e = 0; e <= p.max_e; ++e) p.inv[j * (p.max_e + 1) + e] = std::pow(z, -e);
  }
  return p;
}

Contour MakeContour(const LewisSection& s, int n) {
  Contour c;
  c.dtheta = kPi / n;
  for (int j = 0; j < n; ++j) {
    const double th = (j + 0.5) * c.dtheta;
    const cd z = std::polar(1.0, th);
    c.zeta.push_back(z);
    c.w.push_back(s.scale_m * (z + s.a1 / z + s.a3 / (z * z * z)));
    c.dw.push_back(s.scale_m * (1.0 - s.a1 / (z * z) - 3.0 * s.a3 / (z * z * z * z)) * kI * z);
  }
  return c;
}

enum class Mode { kHeave, kSway, kRoll };

struct Radiation2d {
  std::vector<cd> phi;  // potential per unit velocity on the contour
  cd q = 0.0;           // wave-making singularity strength
};

// Solves one 2-D radiation problem on the Lewis section. omega = inf: phi = 0 on the surface.
Radiation2d Solve(const LewisSection& s, double k, bool infinite, Mode mode, int n_mult,
                  const Contour& c, const ContourPowers& zp, const std::vector<cd>& source) {
  const bool sym = mode == Mode::kHeave;
  const int n = static_cast<int>(c.w.size());
  const int n_src = infinite ? 0 : 1;
  const int n_const = sym ? 0 : 1;
  const int cols = n_src + n_mult + n_const;
  Eigen::MatrixXcd a_stream(n, cols), a_pot(n, cols);
  Eigen::VectorXcd rhs(n);
  const double km = k * s.scale_m;
  for (int r = 0; r < n; ++r) {
    const cd w = c.w[r];
    auto zinv = [&](int e) { return zp(r, e); };  // std::pow(zeta_r, -e)
    int col = 0;
    if (!infinite) {
      cd f, g;
      if (sym) {
        f = source[r];
        g = StandingG(w, k);
      } else {
        f = -1.0 / w + kI * k * source[r];
        g = kI * k * StandingG(w, k);
      }
      // Outgoing combination Re f - i Re g (time factor e^{i w t}).
      a_pot(r, col) = f.real() - kI * g.real();
      a_stream(r, col) = f.imag() - kI * g.imag();
      ++col;
    }
    for (int m = 1; m <= n_mult; ++m, ++col) {
      cd f;
      if (infinite) {
        f = sym ? kI * zinv(2 * m - 1) : kI * zinv(2 * m);
      } else if (sym) {
        f = zinv(2 * m) +
            kI * km *
                (-zinv(2 * m - 1) / (2.0 * m - 1) + s.a1 * zinv(2 * m + 1) / (2.0 * m + 1) +
                 3.0 * s.a3 * zinv(2 * m + 3) / (2.0 * m + 3));
      } else {
        f = zinv(2 * m + 1) +
            kI * km *
                (-zinv(2 * m) / (2.0 * m) + s.a1 * zinv(2 * m + 2) / (2.0 * m + 2) +
                 3.0 * s.a3 * zinv(2 * m + 4) / (2.0 * m + 4));
      }
      a_pot(r, col) = f.real();
      a_stream(r, col) = f.imag();
    }
    if (n_const) {
      a_pot(r, col) = 0.0;
      a_stream(r, col) = -1.0;  // unknown constant of the stream function
    }
    // Body stream function for unit velocity: heave (+y) -x, sway (+x) y, rotation -(x^2+y^2)/2.
    const double x = w.real(), y = w.imag();
    rhs(r) = mode == Mode::kHeave ? -x : (mode == Mode::kSway ? y : -0.5 * (x * x + y * y));
  }
  const Eigen::VectorXcd sol = a_stream.householderQr().solve(rhs);
  Radiation2d out;
  out.phi.resize(n);
  Eigen::VectorXcd coef = sol;
  if (n_const) coef(cols - 1) = 0.0;
  const Eigen::VectorXcd phi = a_pot * coef;
  for (int r = 0; r < n; ++r) out.phi[r] = phi(r);
  out.q = infinite ? cd(0.0) : sol(0);
  return out;
}

// Forces per unit length in strip axes on the body from potential phi (pressure -i w rho phi):
// fx = -int p dy, fy = int p dx, m = int p (x dx + y dy) over the contour, theta 0 -> pi.
struct StripForce {
  cd fx, fy, m;
};
StripForce Integrate(const Contour& c, const std::vector<cd>& p) {
  StripForce f{0.0, 0.0, 0.0};
  for (size_t r = 0; r < c.w.size(); ++r) {
    const double dx = c.dw[r].real() * c.dtheta, dy = c.dw[r].imag() * c.dtheta;
    const double x = c.w[r].real(), y = c.w[r].imag();
    f.fx += -p[r] * dy;
    f.fy += p[r] * dx;
    f.m += p[r] * (x * dx + y * dy);
  }
  return f;
}

bool LewisValid(const LewisSection& s) {
  if (!(s.scale_m > 0) || !std::isfinite(s.a1) || !std::isfinite(s.a3)) return false;
  for (int j = 0; j <= 200; ++j) {
    const double th = 0.5 * kPi * j / 200.0;
    const double x = s.scale_m * ((1 + s.a1) * std::cos(th) + s.a3 * std::cos(3 * th));
    const double y = s.scale_m * ((1 - s.a1) * std::sin(th) - s.a3 * std::sin(3 * th));
    const cd z = std::polar(1.0, th);
    const double jac = std::abs(1.0 - s.a1 / (z * z) - 3.0 * s.a3 / (z * z * z * z));
    if (x < -1e-9 || y < -1e-9 || jac < 1e-3) return false;
  }
  return true;
}

LewisSection LewisRaw(double b, double d, double sigma) {
  LewisSection s;
  s.half_beam_m = b;
  s.draft_m = d;
  s.sigma = sigma;
  const double h = b / d;
  const double r = (h - 1.0) / (h + 1.0);
  const double c1 = (3.0 + 4.0 * sigma / kPi) + (1.0 - 4.0 * sigma / kPi) * r * r;
  const double disc = 9.0 - 2.0 * c1;
  if (disc < 0) {
    s.scale_m = -1.0;
    return s;
  }
  s.a3 = (-c1 + 3.0 + std::sqrt(disc)) / c1;
  s.a1 = (1.0 + s.a3) * r;
  s.scale_m = b / (1.0 + s.a1 + s.a3);
  return s;
}

}  // namespace

LewisSection MakeLewisSection(double half_beam_m, double draft_m, double sigma) {
  LewisSection s = LewisRaw(half_beam_m, draft_m, sigma);
  if (LewisValid(s)) return s;
  // Bisect sigma toward pi/4 (a valid, nearly elliptic form) until the form is valid.
  double good = kPi / 4.0, bad = sigma;
  LewisSection g = LewisRaw(half_beam_m, draft_m, good);
  assert(LewisValid(g));
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (good + bad);
    LewisSection t = LewisRaw(half_beam_m, draft_m, mid);
    if (LewisValid(t)) {
      good = mid;
      g = t;
    } else {
      bad = mid;
    }
  }
  return g;
}

double LewisHeaveAddedMassInf(const LewisSection& s, double rho) {
  return 0.5 * rho * kPi * s.scale_m * s.scale_m * ((1 + s.a1) * (1 + s.a1) + 3 * s.a3 * s.a3);
}

namespace {

constexpr int kRadiationPoints = 72;  // contour points of the radiation problem

SectionCoefficients SectionRadiationOn(const LewisSection& s, double omega, double rho, double g,
                                       int n_mult, const ContourPowers& zp) {
  const bool infinite = !std::isfinite(omega);
  const double k = infinite ? 0.0 : omega * omega / g;
  const Contour c = MakeContour(s, kRadiationPoints);
  std::vector<cd> source(c.w.size());
  if (!infinite)
    for (size_t r = 0; r < c.w.size(); ++r) source[r] = SourceF(c.w[r], k);
  SectionCoefficients out;
  // Force/velocity F = -(i w a + b) V  ->  a = -Im(F)/w, b = -Re(F). With p = -i w rho phi,
  // F = -i w rho I[phi], so a = rho Re I[phi], b = -w rho Im I[phi]... evaluated per mode below.
  auto coef = [&](cd integral, double* a, double* b) {
    *a = rho * integral.real();
    *b = infinite ? 0.0 : -omega * rho * integral.imag();
    // F = -i w rho I = -(i w a + b): a = rho Re I, b = -w rho Im I.
  };
  const Radiation2d heave = Solve(s, k, infinite, Mode::kHeave, n_mult, c, zp, source);
  const Radiation2d sway = Solve(s, k, infinite, Mode::kSway, n_mult, c, zp, source);
  const Radiation2d rot = Solve(s, k, infinite, Mode::kRoll, n_mult, c, zp, source);
  const StripForce fh = Integrate(c, heave.phi);
  const StripForce fs = Integrate(c, sway.phi);
  const StripForce fr = Integrate(c, rot.phi);
  double a_yy, b_yy, a_xx, b_xx, a_rx, b_rx, a_xr, b_xr, a_rr, b_rr;
  coef(fh.fy, &a_yy, &b_yy);
  coef(fs.fx, &a_xx, &b_xx);
  coef(fs.m, &a_rx, &b_rx);
  coef(fr.fx, &a_xr, &b_xr);
  coef(fr.m, &a_rr, &b_rr);
  // Strip axes (x = ship y, y = -ship z, rotation = -roll) to ship axes.
  out.a33 = a_yy;
  out.b33 = b_yy;
  out.a22 = a_xx;
  out.b22 = b_xx;
  out.a24 = -0.5 * (a_xr + a_rx);
  out.b24 = -0.5 * (b_xr + b_rx);
  out.a44 = a_rr;
  out.b44 = b_rr;
  if (!infinite) {
    out.b33_energy = rho * omega * kPi * kPi * std::norm(heave.q);
    out.b22_energy = rho * omega * std::pow(k * kPi * std::abs(sway.q), 2);
  }
  return out;
}

}  // namespace

SectionCoefficients SectionRadiation(const LewisSection& s, double omega, double rho, double g,
                                     int n_mult) {
  return SectionRadiationOn(s, omega, rho, g, n_mult, MakeContourPowers(kRadiationPoints, n_mult));
}

HullStations OsvStations(const OsvParticulars& p) {
  HullStations h;
  const int n = p.n_sections;
  h.dx_m = p.length_m / n;
  // Sectional area curve s(u), u = 2x/L: parallel middle body |u| <= u_m, fore 1 - t^2,
  // aft 1 - (1 - s_tr) t^3, t the normalised distance from the middle body; u_m from C_P.
  const double cp = p.block_coefficient / p.midship_coefficient;
  const double fore_mean = 2.0 / 3.0, aft_mean = 1.0 - (1.0 - p.transom_area_ratio) / 4.0;
  const double u_m =
      std::clamp((2.0 * cp - fore_mean - aft_mean) / (2.0 - fore_mean - aft_mean), 0.0, 0.9);
  for (int i = 0; i < n; ++i) {
    const double x = -0.5 * p.length_m + (i + 0.5) * h.dx_m;
    const double u = 2.0 * x / p.length_m;
    double s = 1.0, bw = 1.0;
    if (u > u_m) {
      const double t = (u - u_m) / (1.0 - u_m);
      s = 1.0 - t * t;
      bw = std::sqrt(std::max(0.0, 1.0 - std::pow(t, 2.5)));
    } else if (u < -u_m) {
      const double t = (-u - u_m) / (1.0 - u_m);
      s = 1.0 - (1.0 - p.transom_area_ratio) * t * t * t;
      bw = 1.0 - 0.05 * t * t;
    }
    const double b = std::max(0.02 * p.beam_m, 0.5 * p.beam_m * bw);
    const double area = s * p.midship_coefficient * p.beam_m * p.draft_m;
    const double sigma = std::clamp(area / (2.0 * b * p.draft_m), 0.3, 0.995);
    h.x_m.push_back(x);
    h.sections.push_back(MakeLewisSection(b, p.draft_m, sigma));
  }
  return h;
}

namespace {

// Hydrostatic sums over the Lewis sections (area and centroid by contour integration).
struct HullSums {
  double vol = 0, mx = 0, mz = 0, awp = 0, awp_x = 0, awp_xx = 0, it = 0;
  std::vector<double> area;
};

HullSums SumHull(const HullStations& h) {
  HullSums out;
  const size_t ns = h.sections.size();
  const double dx = h.dx_m;
  double vol = 0, mx = 0, mz = 0, awp = 0, awp_x = 0, awp_xx = 0, it = 0;
  std::vector<double> area(ns);
  for (size_t i = 0; i < ns; ++i) {
    const auto& s = h.sections[i];
    const double m2 = s.scale_m * s.scale_m;
    area[i] = 0.5 * kPi * m2 * (1 - s.a1 * s.a1 - 3 * s.a3 * s.a3);
    // Centroid depth by Green's theorem on the contour: z_c = -int y^2/2 dx / A (y down).
    const Contour c = MakeContour(s, 400);
    double mom = 0.0;
    for (size_t r = 0; r < c.w.size(); ++r)
      mom += -0.5 * c.w[r].imag() * c.w[r].imag() * c.dw[r].real() * c.dtheta;
    const double zc = -mom / area[i];  // z up
    const double x = h.x_m[i], b = s.half_beam_m;
    vol += area[i] * dx;
    mx += x * area[i] * dx;
    mz += zc * area[i] * dx;
    awp += 2 * b * dx;
    awp_x += x * 2 * b * dx;
    awp_xx += x * x * 2 * b * dx;
    it += 2.0 / 3.0 * b * b * b * dx;
  }
  out = {vol, mx, mz, awp, awp_x, awp_xx, it, std::move(area)};
  return out;
}

}  // namespace

OsvHydrostatics ComputeOsvHydrostatics(const OsvParticulars& p) {
  const HullSums h = SumHull(OsvStations(p));
  OsvHydrostatics out;
  out.volume_m3 = h.vol;
  out.kb_m = p.draft_m + h.mz / h.vol;
  out.bm_m = h.it / h.vol;
  out.gm_m = out.kb_m + out.bm_m - p.kg_m;
  return out;
}

HydroDatabase BuildStripTheoryDatabase(const OsvParticulars& p) {
  HydroDatabase db;
  db.source = "strip:osv";
  db.water_density_kg_m3 = p.water_density_kg_m3;
  db.gravity_mps2 = p.gravity_mps2;
  const double rho = p.water_density_kg_m3, g = p.gravity_mps2;
  const HullStations h = OsvStations(p);
  const size_t ns = h.sections.size();
  const double dx = h.dx_m;

  // Hydrostatics from the Lewis sections (area and centroid by contour integration).
  const HullSums sums = SumHull(h);
  const double vol = sums.vol, mx = sums.mx, mz = sums.mz, awp = sums.awp, awp_x = sums.awp_x,
               awp_xx = sums.awp_xx, it = sums.it;
  const std::vector<double>& area = sums.area;
  db.volume_m3 = vol;
  db.p_OB = {mx / vol, 0.0, mz / vol};
  db.c_waterplane(2, 2) = rho * g * awp;
  db.c_waterplane(2, 4) = db.c_waterplane(4, 2) = -rho * g * awp_x;
  db.c_waterplane(3, 3) = rho * g * it;
  db.c_waterplane(4, 4) = rho * g * awp_xx;
  const double mass = rho * vol;
  db.p_OG = {db.p_OB.x(), 0.0, p.kg_m - p.draft_m};
  Eigen::Matrix3d ig = Eigen::Matrix3d::Zero();
  ig(0, 0) = mass * std::pow(p.r_xx_over_b * p.beam_m, 2);
  ig(1, 1) = mass * std::pow(p.r_yy_over_l * p.length_m, 2);
  ig(2, 2) = mass * std::pow(p.r_zz_over_l * p.length_m, 2);
  db.m_rb = RigidBodyMassMatrix(mass, db.p_OG, ig);

  // Radiation, integrated along the length.
  auto integrate = [&](const std::vector<SectionCoefficients>& sc, Matrix6d* a, Matrix6d* b) {
    a->setZero();
    b->setZero();
    for (size_t i = 0; i < ns; ++i) {
      const double x = h.x_m[i];
      const auto& c = sc[i];
      (*a)(2, 2) += c.a33 * dx;
      (*a)(2, 4) += -x * c.a33 * dx;
      (*a)(4, 4) += x * x * c.a33 * dx;
      (*a)(1, 1) += c.a22 * dx;
      (*a)(1, 3) += c.a24 * dx;
      (*a)(1, 5) += x * c.a22 * dx;
      (*a)(3, 3) += c.a44 * dx;
      (*a)(3, 5) += x * c.a24 * dx;
      (*a)(5, 5) += x * x * c.a22 * dx;
      (*b)(2, 2) += c.b33 * dx;
      (*b)(2, 4) += -x * c.b33 * dx;
      (*b)(4, 4) += x * x * c.b33 * dx;
      (*b)(1, 1) += c.b22 * dx;
      (*b)(1, 3) += c.b24 * dx;
      (*b)(1, 5) += x * c.b22 * dx;
      (*b)(3, 3) += c.b44 * dx;
      (*b)(3, 5) += x * c.b24 * dx;
      (*b)(5, 5) += x * x * c.b22 * dx;
    }
    for (int r = 0; r < 6; ++r)
      for (int q = r + 1; q < 6; ++q) {
        (*a)(q, r) = (*a)(r, q);
        (*b)(q, r) = (*b)(r, q);
      }
    (*a)(0, 0) = 0.05 * mass;  // surge: documented simplification
  };
  constexpr int kMultipoles = 12;  // SectionRadiation's default
  const ContourPowers zp = MakeContourPowers(kRadiationPoints, kMultipoles);
  std::vector<SectionCoefficients> sc_inf(ns);
  for (size_t i = 0; i < ns; ++i)
    sc_inf[i] = SectionRadiationOn(h.sections[i], std::numeric_limits<double>::infinity(), rho, g,
                                   kMultipoles, zp);
  Matrix6d dummy;
  integrate(sc_inf, &db.a_inf, &dummy);

  std::vector<Contour> fk_contours;
  for (size_t i = 0; i < ns; ++i) fk_contours.push_back(MakeContour(h.sections[i], 48));
  // Frequencies: geometric spacing, denser at low frequency.
  const int nw = p.n_frequencies;
  db.heading_rad.resize(p.n_headings);
  for (int hh = 0; hh < p.n_headings; ++hh) db.heading_rad[hh] = 2 * kPi * hh / p.n_headings;
  db.excitation.assign(p.n_headings, std::vector<Vector6cd>(nw, Vector6cd::Zero()));
  for (int iw = 0; iw < nw; ++iw) {
    const double w =
        p.omega_min_rad_s * std::pow(p.omega_max_rad_s / p.omega_min_rad_s, iw / (nw - 1.0));
    const double k = w * w / g;
    std::vector<SectionCoefficients> sc(ns);
    for (size_t i = 0; i < ns; ++i)
      sc[i] = SectionRadiationOn(h.sections[i], w, rho, g, kMultipoles, zp);
    Matrix6d a, b;
    integrate(sc, &a, &b);
    db.omega_rad_s.push_back(w);
    db.added_mass.push_back(a);
    db.damping.push_back(b);
    // Excitation per heading: Froude-Krylov on the contour + relative-motion diffraction.
    for (int hh = 0; hh < p.n_headings; ++hh) {
      const double beta = db.heading_rad[hh];
      Vector6cd x = Vector6cd::Zero();
      for (size_t i = 0; i < ns; ++i) {
        const auto& s = h.sections[i];
        const double xs = h.x_m[i];
        const Contour& c = fk_contours[i];
        std::vector<cd> pinc(c.w.size());
        for (size_t r = 0; r < c.w.size(); ++r) {
          // Strip point (x_s, y_s) = (ship y, -ship z): p = rho g e^{kz} e^{-ik y sin beta}.
          pinc[r] = rho * g * std::exp(-k * c.w[r].imag()) *
                    std::exp(-kI * k * c.w[r].real() * std::sin(beta));
        }
        const StripForce fk = Integrate(c, pinc);
        const cd f2_fk = fk.fx, f3_fk = -fk.fy, f4_fk = -fk.m;
        const auto& cc = sc[i];
        // Equivalent wave motions from the FK loads (Journee 2001, ch. 5).
        const cd zeta3 = f3_fk / (rho * g * 2.0 * s.half_beam_m);
        const cd acc2 = f2_fk / (rho * area[i]);
        const cd f3 = f3_fk + (-w * w * cc.a33 + kI * w * cc.b33) * zeta3;
        const cd f2 = f2_fk + (cc.a22 + cc.b22 / (kI * w)) * acc2;
        const cd f4 = f4_fk + (cc.a24 + cc.b24 / (kI * w)) * acc2;
        const cd ph = std::exp(-kI * k * xs * std::cos(beta)) * dx;
        x(1) += f2 * ph;
        x(2) += f3 * ph;
        x(3) += f4 * ph;
        x(4) += -xs * f3 * ph;
        x(5) += xs * f2 * ph;
        // Surge: Froude-Krylov on the sectional area (long-wave form), u-dot at the centroid.
        const double zc = -0.5 * p.draft_m;
        x(0) += rho * area[i] * 1.05 * kI * w * w * std::cos(beta) * std::exp(k * zc) * ph;
      }
      db.excitation[hh][iw] = x;
    }
  }
  return db;
}

}  // namespace hils::sim::hydro
