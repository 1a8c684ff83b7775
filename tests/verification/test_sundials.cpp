// exploratory
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mgd/integrate/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

const std::vector<std::string> kIntegrators = {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk", "arkode-imex"};

constexpr double T0 = 298.0, gamma0 = 1.99, rho0 = 8960.0, C0 = 3933.0, S1 = 1.5, Cv = 385.0;

std::string copper(const std::string& G, const std::string& hardening) {
  return "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G " + G +
         "\n Cv 385\n" + hardening + "Done\n";
}
const std::string kJC =
    " hardening \"JohnsonCook\"\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n mjc 1.09\n";

mgd::RunResult run(const std::string& text, const std::string& integ, double rtol, double atol) {
  const mgd::Scene scene = mgd::parseScene(text, "test.path");
  mgd::RunOptions opt;
  opt.integrator = integ;
  opt.rtol = rtol;
  opt.atol = atol;
  auto rep = mgd::runScene(scene, opt);
  EXPECT_TRUE(rep.result.ok) << rep.result.failure;
  std::printf("  [%s] %.3f s, steps %ld events %ld\n", integ.c_str(), rep.wallSeconds, rep.result.stats.steps,
              rep.result.stats.events);
  return rep.result;
}

double pExact(double J, double U) {
  const double eta = 1 - J;
  if (eta > 0) return rho0 * (C0 * C0 * eta * (1 - gamma0 * eta / 2) / std::pow(1 - S1 * eta, 2) + gamma0 * U);
  return rho0 * (C0 * C0 * eta + gamma0 * U);
}

TEST(SundialsExplore, All) {
  for (const auto& integ : kIntegrators) {
    std::printf("== %s\n", integ.c_str());
    {  // isentrope
      const auto r = run(copper("0", "") + "Path\n Output rows 11\n Ramp 1e-4 F11 0.9\nDone\n", integ, 1e-10, 1e-11);
      double errT = 0;
      for (const auto& row : r.rows) {
        const auto& s = row.state;
        errT = std::max(errT, std::abs(s.T / (T0 * std::exp(gamma0 * (1 - s.J()))) - 1));
      }
      const auto& s = r.rows.back().state;
      std::printf("isentrope errT %.3e  U %.10e (%.3e) p %.10e (%.3e)\n", errT, s.U, s.U / 9.538203e4 - 1, s.p,
                  s.p / 18.975052e9 - 1);
      for (double rt : {1e-4, 1e-6, 1e-8}) {
        const auto r2 = run(copper("0", "") + "Path\n Output rows 11\n Ramp 1e-4 F11 0.9\nDone\n", integ, rt, rt / 10);
        double e = 0;
        for (const auto& row : r2.rows) e = std::max(e, std::abs(row.state.T / (T0 * std::exp(gamma0 * (1 - row.state.J()))) - 1));
        std::printf("   rtol %.0e errT %.3e  ratio %.3g\n", rt, e, e / rt);
      }
    }
    {  // free heating
      const auto r = run(copper("48000", kJC) +
                             "Path\n Output rows 101\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal temperature 600\nDone\n",
                         integ, 1e-10, 1e-11);
      const double Tinf = C0 * C0 / (Cv * gamma0 * gamma0);
      double eJ = 0, es = 0;
      for (const auto& row : r.rows) {
        const auto& s = row.state;
        const double q = -(C0 * C0 / (gamma0 * gamma0)) * std::log((Tinf - s.T) / (Tinf - T0));
        eJ = std::max(eJ, std::abs(s.J() / (1 + gamma0 * q / (C0 * C0)) - 1));
        es = std::max(es, s.sigma().cwiseAbs().maxCoeff());
      }
      std::printf("freeheat eJ %.3e  maxsig %.3e Pa  Tend %.12g\n", eJ, es, r.rows.back().state.T);
    }
    {  // heating energy
      const auto r = run(copper("48000", kJC) +
                             "Path\n Output rows 101\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal heating 38500\nDone\n",
                         integ, 1e-10, 1e-11);
      const auto& s = r.rows.back().state;
      const double Tinf = C0 * C0 / (Cv * gamma0 * gamma0);
      const double Jx = 1 + gamma0 * 38500 / (C0 * C0);
      const double Tx = Tinf - (Tinf - T0) * std::exp(-gamma0 * gamma0 * 38500 / (C0 * C0));
      std::printf("heatE J %.12g (%.3e)  T %.12g (%.3e)  q %.12g  Jx %.12g Tx %.12g\n", s.J(), s.J() / Jx - 1, s.T,
                  s.T / Tx - 1, s.q, Jx, Tx);
    }
    {  // constrained
      const auto r = run(copper("48000", kJC) + "Path\n Output rows 101\n Hold 1e-3 thermal temperature 600\nDone\n",
                         integ, 1e-10, 1e-11);
      const auto& s = r.rows.back().state;
      const double px = rho0 * gamma0 * Cv * (600 - T0);
      std::printf("constr p %.15g (%.3e) T %.15g U %.3e sxx %.3e\n", s.p, s.p / px - 1, s.T, s.U / (Cv * (600 - T0)) - 1,
                  s.sigma()(0, 0) / -px - 1);
    }
    {  // EPP
      const auto r = run(copper("48000", " hardening \"Linear\"\n yield 120\n") +
                             "Path\n Output rows 101\n Ramp 1e-5 F11 0.99\nDone\n",
                         integ, 1e-10, 1e-11);
      double e = 0;
      int n = 0;
      for (const auto& row : r.rows)
        if (row.state.alpha > 0) {
          ++n;
          e = std::max(e, std::abs((-row.state.sigma()(0, 0) - row.state.p) / 80e6 - 1));
        }
      std::printf("EPP n %d err %.3e\n", n, e);
      const auto r2 = run(copper("48000", " hardening \"Linear\"\n yield 120\n Ep 1000\n") +
                              "Path\n Output rows 101\n Ramp 1e-5 F11 0.995\nDone\n",
                          integ, 1e-10, 1e-11);
      const auto& s = r2.rows.back().state;
      const double ee = -std::log(0.995), G = 48e9, H = 1e9, Y0 = 120e6;
      std::printf("LinH alpha %.3e seq %.3e\n", s.alpha / ((2 * G * ee - Y0) / (3 * G + H)) - 1,
                  mgd::vonMises(s.s) / (Y0 + H * (2 * G * ee - Y0) / (3 * G + H)) - 1);
    }
    {  // consistency
      const auto sc = mgd::loadScene(MGD_SOURCE_DIR "/paths/copper_uniaxial_strain_1e3.path");
      mgd::RunOptions opt;
      opt.integrator = integ;
      opt.rtol = 1e-10;
      opt.atol = 1e-11;
      const auto rep = mgd::runScene(sc, opt);
      const auto& s = rep.result.rows.back().state;
      std::printf("JC %.3f s events %ld: sxx %.10g p %.10g T %.10g alpha %.10g\n", rep.wallSeconds,
                  rep.result.stats.events, s.sigma()(0, 0), s.p, s.T, s.alpha);
      double e = 0;
      for (const auto& row : rep.result.rows) {
        const double pe = pExact(row.state.J(), row.state.U);
        e = std::max(e, std::abs(row.state.p - pe) / (std::abs(pe) + 1));
      }
      const auto r = run(copper("48000", kJC) + "Path\n Output rows 101\n Ramp 1e-4 F11 0.95 syy 0 szz 0\nDone\n",
                         integ, 1e-10, 1e-11);
      double e2 = 0, sl = 0;
      for (const auto& row : r.rows) {
        const double pe = pExact(row.state.J(), row.state.U);
        e2 = std::max(e2, std::abs(row.state.p - pe) / (std::abs(pe) + 1));
        sl = std::max(sl, std::abs(row.state.sigma()(1, 1)));
      }
      std::printf("consist %.3e mixed %.3e (lat %.3e) pend %.6g\n", e, e2, sl, r.rows.back().state.p);
    }
    {  // shock
      const auto r = run(copper("48000", kJC) + "Path\n Shock up 500\nDone\n", integ, 1e-10, 1e-11);
      for (const auto& row : r.rows)
        if (row.shock) {
          const auto& s = row.state;
          std::printf("shock Us %.12g up %.12g  sig %.3e J %.3e U %.3e  p %.3e\n", row.Us, row.up,
                      -s.sigma()(0, 0) / (rho0 * row.Us * row.up) - 1, s.J() - (1 - row.up / row.Us),
                      s.U / (row.up * row.up / 2) - 1, s.p / pExact(s.J(), s.U) - 1);
        }
    }
  }
}

}  // namespace
