// libFuzzer target 1: the material parser.  The input is lexed (mgd::lexCommands) and every
// Material block in it is parsed with mgd::parseMaterialBlock, as parseScene does; a block that
// parses must satisfy what the parser promises (SPEC §2: rho, C0, Cv > 0, G >= 0, a non-empty id),
// and its derived quantities (mgdriver check) are computed.  InputError is the expected reaction
// to bad input; any other exception, a crash, a sanitizer report, a leak or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/material_parser.hpp"
#include "mgd/material/material.hpp"

namespace {

constexpr const char* kTarget = "fuzz_material";
constexpr const char* kFile = "fuzz.material";

void checkMaterial(const mgd::MaterialSpec& m) {
  if (m.id.empty()) mgd_fuzz::bug(kTarget, "material parsed with an empty id");
  if (mgd::hasEosTensionOptions(m.type)) {  // HEMGEOSMaterial's UJOption and Kmax
    if (m.eos.tensionLaw < 0 || m.eos.tensionLaw > 2) mgd_fuzz::bug(kTarget, "HEMGEOS tension branch outside UJOption 0..2");
    if (!(m.eos.etaCap > 0.0)) mgd_fuzz::bug(kTarget, "Kmax cap eta_cap <= 0 or NaN");
    if (m.eos.etaCap < 1e300 && !(m.eos.bulkModulusRatio(m.eos.etaCap) <= m.Kmax * (1.0 + 1e-9)))
      mgd_fuzz::bug(kTarget, "K/K0 above Kmax at eta_cap");
  } else if (m.wasSet("kmax") || m.wasSet("ujoption")) {
    mgd_fuzz::bug(kTarget, "an MGEOSMaterial parsed with a HEMGEOS-only property");
  }
  if (!(m.eos.rho0 > 0.0)) mgd_fuzz::bug(kTarget, "material parsed with rho <= 0 or NaN");
  if (!(m.eos.C0 > 0.0)) mgd_fuzz::bug(kTarget, "material parsed with C0 <= 0 or NaN");
  if (!(m.Cv > 0.0)) mgd_fuzz::bug(kTarget, "material parsed with Cv <= 0 or NaN");
  if (!(m.G >= 0.0)) mgd_fuzz::bug(kTarget, "material parsed with G < 0 or NaN");
  if (!(m.eos.gamma0 >= 0.0)) mgd_fuzz::bug(kTarget, "material parsed with gamma0 < 0 or NaN");
  if (m.taylorQuinney && !(*m.taylorQuinney >= 0.0 && *m.taylorQuinney <= 1.0))
    mgd_fuzz::bug(kTarget, "material parsed with TaylorQuinney outside [0, 1]");
  const mgd::DerivedQuantities d = mgd::deriveQuantities(m);
  if (!(d.etaMax >= 0.0)) mgd_fuzz::bug(kTarget, "compression limit eta_max < 0 or NaN");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<mgd_fuzz::Source> sources = {{kFile, mgd_fuzz::lineCount(text)}};
  std::vector<mgd::Command> cmds;
  mgd_fuzz::guarded(kTarget, sources, [&] { cmds = mgd::lexCommands(text, kFile); });
  std::vector<mgd::Warning> warnings;
  for (std::size_t i = 0; i < cmds.size();) {
    if (!mgd::iequals(cmds[i].keyword, "Material")) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    bool parsed = false;
    mgd_fuzz::guarded(kTarget, sources, [&] {
      const mgd::MaterialSpec m = mgd::parseMaterialBlock(cmds, i, warnings);
      parsed = true;
      checkMaterial(m);
    });
    if (!parsed) i = start + 1;  // the next block, as a reader recovering from the error would
    else if (i <= start || i > cmds.size()) mgd_fuzz::bug(kTarget, "parseMaterialBlock left i outside the block");
  }
  for (const mgd::Warning& w : warnings)
    if (w.loc.file != kFile || w.message.empty()) mgd_fuzz::bug(kTarget, "a warning without file or message");
  return 0;
}
