// State of the material point (SPEC §3): F, Cauchy stress sigma = s - p I, internal energy U per unit
// initial mass, temperature T, equivalent plastic strain alpha, plastic strain tensor, dissipated
// energy phi, heat supplied q.
#pragma once

#include "mgd/tensor.hpp"

namespace mgd {

struct PointState {
  double t = 0.0;                       ///< time, s
  Mat3 F = Mat3::Identity();            ///< deformation gradient
  Mat3 s = Mat3::Zero();                ///< Cauchy stress deviator, Pa
  double p = 0.0;                       ///< Cauchy pressure, Pa (compression positive)
  double U = 0.0;                       ///< internal energy, J/kg of initial mass
  double T = 298.0;                     ///< temperature, K
  double alpha = 0.0;                   ///< equivalent plastic strain
  double alphaRate = 0.0;               ///< plastic strain rate of the last step, 1/s
  Mat3 plasticStrain = Mat3::Zero();    ///< plastic strain: integral of Dp (MGEOS), ln V - ln Ve (HEMGEOS)
  double phi = 0.0;                     ///< cumulative dissipated energy, J/kg
  double q = 0.0;                       ///< cumulative heat supplied, J/kg (U = work + q)
  /// HEMGEOSMaterial: isochoric elastic left Cauchy-Green tensor Be_bar = J^(-2/3) Fe Fe^T (det = 1).
  Mat3 Be = Mat3::Identity();
  /// nairnCompat (MGEOS, usavg, adiabatic): the temperature rise of the step's second half-step pass,
  /// which the 2015 code adds to T only in the next step's particle update (its archived T lags it), K.
  double pendingHeatK = 0.0;

  double J() const { return F.determinant(); }
  Mat3 sigma() const { return s - p * Mat3::Identity(); }
};

}  // namespace mgd
