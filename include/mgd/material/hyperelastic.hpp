// Kinematics of HEMGEOSMaterial's multiplicative plasticity (SPEC §3.5; Simo & Hughes, Computational
// Inelasticity (1998) §9.2-9.3): the isochoric elastic left Cauchy-Green tensor Be_bar (det = 1), its
// neo-Hookean Kirchhoff deviator tau' = G dev(Be_bar), and the plastic strain it implies.
#pragma once

#include "mgd/tensor.hpp"

namespace mgd {

/// The Cauchy deviator of HEMGEOS: s = tau'/J = G dev(Be_bar)/J (G already scaled by G(p,T)/G0).
inline Mat3 hyperelasticDeviator(const Mat3& BeBar, double G, double J) { return (G / J) * dev(BeBar); }

/// Be_bar with a given deviator A (tr A = 0) and det = 1: A + x I with x the root of det(A + x I) = 1,
/// x^3 + I2(A) x + det(A) - 1 = 0 with I2 = -tr(A^2)/2 (Simo & Miehe's volume-preserving correction
/// of the return map, Simo & Hughes eq. 9.3.33).  `guess` is tr(Be_bar_trial)/3.
Mat3 unimodularWithDeviator(const Mat3& A, double guess);

/// Logarithmic plastic strain ln V - ln Ve = (ln Bbar - ln Be_bar)/2, with Bbar = J^(-2/3) F F^T.
Mat3 henckyPlasticStrain(const Mat3& F, const Mat3& BeBar);

/// Symmetric positive-definite matrix logarithm.
Mat3 logSpd(const Mat3& A);

}  // namespace mgd
