// Linked from the core layer's objects alone (tests/CMakeLists.txt, mgd_core_only): every symbol the core
// uses resolves without io, run or apps.  Runs every integrator of the core's table on a material and a
// path built in code (no parser): seed copper's EOS, elastic, F11 1 -> 0.99.
#include <cmath>
#include <cstdio>

#include "mgd/integrate/integrator.hpp"

int main() {
  mgd::MaterialSpec m;
  m.id = "copper";
  m.eos.rho0 = 8960.0;
  m.eos.C0 = 3933.0;
  m.eos.S1 = 1.5;
  m.eos.gamma0 = 1.99;
  m.G = 48e9;
  m.Cv = 385.0;
  configureEos(m);
  mgd::PathSpec path;
  path.materialId = "copper";
  path.output.rows = 11;
  mgd::Segment ramp;
  ramp.duration = 1e-5;
  ramp.Ftarget[0] = 0.99;
  path.segments.push_back(ramp);
  int failures = 0;
  for (const auto& e : mgd::integratorTable()) {
    const mgd::MGEOSModel model(m, path.T0);
    mgd::RunOptions opt;
    opt.integrator = std::string(e.name);
    const mgd::RunResult r = e.make(e.name)->run(model, path, opt);
    const bool ok = r.ok && !r.rows.empty() && std::abs(r.rows.back().state.F(0, 0) - 0.99) < 1e-12;
    std::printf("%s: %s\n", std::string(e.name).c_str(), ok ? "ok" : r.failure.c_str());
    failures += ok ? 0 : 1;
  }
  return failures == 0 ? 0 : 1;
}
