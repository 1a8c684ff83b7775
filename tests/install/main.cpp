// Uses the installed mgdriver library: the seed copper Hugoniot identity p(J, U_H) = P_H at eta = 0.1
// (tests/data/README.md §5a: P_H = 19.183067 GPa).
#include <cmath>
#include <cstdio>

#include "mgd/eos/mie_gruneisen.hpp"

int main() {
  mgd::MieGruneisen e;
  e.rho0 = 8960.0;
  e.C0 = 3933.0;
  e.S1 = 1.5;
  e.gamma0 = 1.99;
  const double eta = 0.1, PH = e.hugoniotPressure(eta);
  const double p = e.pressure(1.0 - eta, PH * eta / (2.0 * e.rho0));
  std::printf("installed mgdriver: p(eta=0.1, U_H) = %.6f GPa\n", p * 1e-9);
  return std::abs(p * 1e-9 - 19.183067) < 1e-6 ? 0 : 1;
}
