// MGEOSModel (SPEC §3.1-3.5): a material bound to a path, composed of the Mie-Grueneisen EOS, the
// hardening law (hardening/) and the elasticity kind (elasticity/: hypoelastic Jaumann for
// MGEOSMaterial, the seed; neo-Hookean Be_bar for HEMGEOSMaterial), with the energy and temperature laws
// and NairnMPM's explicit per-step update (SPEC §5 `incremental`).  With nairnCompat the update follows
// NairnMPM's own conventions instead (README "How this differs from NairnMPM"; for MGEOS the 2015 code's
// USAVG step of two half-step passes, README "Agreement with the 2015 code").
#pragma once

#include <optional>
#include <string>

#include "mgd/elasticity/elasticity.hpp"
#include "mgd/material/material.hpp"
#include "mgd/material/state.hpp"
#include "mgd/thermo/thermal.hpp"

namespace mgd {

/// Outcome of one constitutive update (no exceptions on the hot path).
struct StepStatus {
  enum class Code { Ok, NonPositiveJ, CompressionLimit, ReturnMapFailed, NegativeTemperature, StressSolveFailed, ShockFailed };
  Code code = Code::Ok;
  std::string message;
  bool ok() const { return code == Code::Ok; }
};

/// Result of the radial return: the plastic strain increment and how it was found.
struct ReturnMapResult {
  double dAlpha = 0.0;
  int iterations = 0;
  bool converged = true;
};

/// Solve g(x) = seqTrial - 3G x - sigma_y(alpha_n + x, x/dt) = 0 for x = Delta alpha on
/// [0, seqTrial/(3G)] (safeguarded Newton with bisection; closed form for linear hardening).
ReturnMapResult radialReturn(const HardeningLaw& law, double seqTrial, double G, const FlowArgs& atStart,
                             double dt);

/// The plastic increment of a step that unloads a point from viscoplastic overstress (a rate-dependent
/// law, seqStart above the static surface sigma_y(alpha_n, 0), seqTrial < seqStart): the flow the
/// overstress keeps up while the step unloads, with alpha, T and p frozen over the step (mgeos.cpp).
double overstressRelaxation(const HardeningLaw& law, double seqStart, double seqTrial, double G,
                            const FlowArgs& atStart, double dt);

/// A material bound to a path: the reference temperature is known, so the law is complete.
class MGEOSModel {
 public:
  MGEOSModel(const MaterialSpec& spec, double Tref);

  const MaterialSpec& spec() const { return spec_; }
  const MieGruneisen& eos() const { return spec_.eos; }
  const HardeningLaw& hardening() const { return law_; }
  const Elasticity& elasticity() const { return elasticity_; }
  double Tref() const { return Tref_; }

  /// At or past the law's melt temperature (sigma_y = 0 there; false for a law that does not melt).
  bool melted(double T) const {
    const auto Tm = meltOnset(law_, 0.0);
    return Tm && spec_.G > 0.0 && T >= *Tm;
  }

  /// Initial state at rest: F = I, sigma = 0, U = 0, T = Tref.
  PointState initialState() const;

  /// Parts of the physics to skip (PhysicsPlan): no T integration, no deviatoric response.
  void setActive(bool temperature, bool deviatoric, bool reducedState = true) {
    temperatureActive_ = temperature;
    deviatoricActive_ = deviatoric;
    reducedState_ = reducedState;
  }
  bool reducedState() const { return reducedState_; }  ///< PhysicsPlan::reducedState
  bool temperatureActive() const { return temperatureActive_; }
  bool deviatoricActive() const { return deviatoricActive_; }

  /// Dissipation per unit alpha (SPEC §3.3), the rule of both integrator families: phi' = c alphaDot with
  /// c = (J/rho0) sigma_y(0; rate, T, p, J) (the plastic power less the energy stored by hardening), or
  /// beta (J/rho0) seq with a Taylor-Quinney fraction beta.
  double dissipationPerAlpha(double J, double T, double p, double seq, double rate) const;
  /// One explicit step from state n to the prescribed F at t + dt (SPEC §5 incremental).  relaxOverstress:
  /// a step that unloads from viscoplastic overstress integrates its relaxation (overstressRelaxation);
  /// false keeps the backward-Euler return, whose response is continuous in F1 (the stress solve's Newton).
  StepStatus incrementalStep(const PointState& n, const Mat3& Fnext, double dt, const ThermalStep& th,
                             PointState& out, bool relaxOverstress = true) const;

 private:
  /// What one mechanical update leaves for the thermal part of the step.
  struct PassResult {
    double dWork = 0.0;            ///< mechanical work, J/kg
    double dPhi = 0.0;             ///< dissipation, J/kg
    double dTthermoelastic = 0.0;  ///< -gamma0 T (J1 - J0) with the T given
  };
  /// The mechanical part of one update from n to the motion's F1 over dt (all but T, U, q and phi), for
  /// the elasticity kind `elastic`.  usavgDF: a USAVG pass's increment dF (null for a whole step);
  /// Tthermo: the temperature of the thermoelastic term.
  template <class Kind>
  StepStatus mechanicalPass(const Kind& elastic, const PointState& n, const Mat3& F1, const Mat3* usavgDF, double dt,
                            double Tthermo, bool relaxOverstress, PointState& out, PassResult& r) const;
  /// The same for the model's kind.
  StepStatus mechanicalPass(const PointState& n, const Mat3& F1, const Mat3* usavgDF, double dt, double Tthermo,
                            bool relaxOverstress, PointState& out, PassResult& r) const;

  MaterialSpec spec_;
  HardeningLaw law_;
  Elasticity elasticity_;
  double Tref_;
  double etaMax_;
  bool temperatureActive_ = true;
  bool deviatoricActive_ = true;
  bool reducedState_ = true;
};

}  // namespace mgd
