// Reader of NairnMPM material blocks (SPEC §2):
//   Material "id","display name","MGEOSMaterial"      (or HEMGEOSMaterial)
//     C0 3933 ... hardening "JohnsonCook" ... Ajc 90 ...
//   Done
// Keywords are case-insensitive; values in NairnMPM's legacy units, stored in SI.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mgd/io/lexer.hpp"
#include "mgd/material/material.hpp"

namespace mgd {

/// Parse the block whose Material line is cmds[i]; on return i indexes the command after Done.
/// Throws InputError for every invalid input; appends warnings (aliases, ignored keywords).
MaterialSpec parseMaterialBlock(const std::vector<Command>& cmds, std::size_t& i,
                                std::vector<Warning>& warnings);

/// Checks of SPEC §2 on a complete material (required properties, ranges, the law's parameters);
/// throws InputError naming the line of the offending property.
void validateMaterial(const MaterialSpec& m);

/// Set a material or hardening-law property by its input keyword, value in input units (sweeps);
/// false if the material has no such property.
bool setMaterialProperty(MaterialSpec& m, const std::string& key, double inputValue);

/// The value of a material or hardening-law property by its input keyword, in input units; none if the
/// material has no such property (or it is unset: TaylorQuinney).
std::optional<double> materialPropertyValue(const MaterialSpec& m, const std::string& key);

/// Every keyword a material block accepts (for suggestions and documentation).
std::vector<std::string> materialKeywords();

/// One-line help of each material keyword: {keyword, help}.
std::vector<std::pair<std::string, std::string>> materialKeywordHelp();

}  // namespace mgd
