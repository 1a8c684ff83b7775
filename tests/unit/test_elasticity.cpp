// The elasticity kinds (include/mgd/elasticity/): which material selects which kind, and, generated for
// every alternative of the Elasticity variant (compiled into mgd_testlaw_tests, whose library has the test
// kind of tests/unit/test_kind.hpp in the variant too), the agreement of a kind's two forms: its rate form (used by
// the continuous integrators) must be the limit dt -> 0 of its incremental update (used by `incremental`),
// for the elastic predictor and for plastic flow at a given rate, and its state block must carry its
// elastic state unchanged.  The two forms are separate code (Jaumann rate vs Hughes-Winget rotation;
// Be_bar' with its volume-preserving term vs the trial Be_bar and Simo & Miehe's correction), so a wrong
// sign or factor in either shows as a difference of O(1) of the rate, where the agreement is to O(dt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <variant>

#include "mgd/elasticity/elasticity.hpp"

namespace {

using mgd::Mat3;

template <class V>
struct AlternativesOf;
template <class... K>
struct AlternativesOf<std::variant<K...>> {
  using type = ::testing::Types<K...>;
};

constexpr double kG = 45e9;  // Pa

/// A velocity gradient with stretch and spin (1/s).
Mat3 velocityGradient() {
  Mat3 L;
  L << -0.8, 0.3, 0.1, -0.2, 0.25, 0.05, 0.15, -0.1, 0.4;
  return L;
}

/// A state the kind itself produced: the elastic predictor from rest to a finite strain F0.
template <class Kind>
mgd::PointState preStrained(const Kind& kind) {
  Mat3 F0;
  F0 << 0.97, 0.02, 0.0, 0.01, 1.01, 0.0, 0.0, 0.0, 1.005;
  const mgd::PointState rest;
  const mgd::StepKinematics k = kind.stepKinematics(rest, F0, nullptr);
  const mgd::ElasticTrial trial = kind.predictor(rest, k, kind.increments(k), kG);
  mgd::PointState st = rest;
  st.F = F0;
  st.s = trial.s;
  st.Be = trial.Be;
  return st;
}

/// The difference quotient of the incremental update over dt along L, and the rate form at its start,
/// both for the elastic state X and for the Cauchy deviator s, at plastic rate adot.
struct TwoForms {
  Mat3 Xquotient, Xrate, squotient, srate;
};
template <class Kind>
TwoForms twoForms(const Kind& kind, double adot, double dt) {
  const mgd::PointState n = preStrained(kind);
  const Mat3 L = velocityGradient();
  // F1 = (I - L dt/2)^-1 (I + L dt/2) Fn: its midpoint velocity gradient (F1 - Fn) Fmid^-1 is L exactly.
  const Mat3 I = Mat3::Identity();
  const Mat3 F1 = (I - 0.5 * dt * L).inverse() * (I + 0.5 * dt * L) * n.F;

  // Incremental: predictor, then a return of dAlpha = adot dt along n = s_trial/seq_trial.
  const mgd::StepKinematics k = kind.stepKinematics(n, F1, nullptr);
  const mgd::StepIncrements inc = kind.increments(k);
  const mgd::ElasticTrial trial = kind.predictor(n, k, inc, kG);
  const double dAlpha = adot * dt;
  const Mat3 flowDir = trial.s / mgd::vonMises(trial.s);
  const Mat3 devEnd = trial.s - 3.0 * trial.Greturn * dAlpha * flowDir;
  mgd::PointState out = n;
  out.F = F1;
  kind.store(n, k, inc, trial, mgd::ReturnedDeviator{dAlpha, flowDir, devEnd, true}, kG, 0.0, false, out);

  // Rate form at the start.
  const Mat3 X = kind.elasticState(kind.stateBlock(n));
  const double J = n.F.determinant();
  const Mat3 s = kind.deviator(X, J, [] { return kG; });
  const double seq = mgd::vonMises(s);
  const Mat3 D = mgd::sym(L), Dd = mgd::dev(D), W = mgd::skew(L);
  const Mat3 Dp = 1.5 * adot * s / seq;
  const mgd::ElasticRateInputs in{D, Dd, W, J, J * D.trace(), kG, adot, Dp};
  TwoForms f;
  f.Xrate = kind.stateRate(X, s, seq, in);
  f.srate = kind.deviatorRate(X, f.Xrate, s, kG, 1.0, in, [] { return 0.0; });
  f.Xquotient = (kind.elasticState(kind.stateBlock(out)) - X) / dt;
  f.squotient = (out.s - n.s) / dt;
  return f;
}

template <class Kind>
class ElasticityKind : public ::testing::Test {};
TYPED_TEST_SUITE(ElasticityKind, AlternativesOf<mgd::Elasticity>::type);

TYPED_TEST(ElasticityKind, StateBlockCarriesTheElasticStateAndTheDeviator) {
  const TypeParam kind{};
  const mgd::PointState st = preStrained(kind);
  ASSERT_GT(mgd::vonMises(st.s), 1e6);  // a real strain: tens of MPa
  const Mat3 X = kind.elasticState(kind.stateBlock(st));
  // The deviator the rate form reads from its state is the one the incremental update wrote.
  const Mat3 s = kind.deviator(X, st.F.determinant(), [] { return kG; });
  EXPECT_LE((s - st.s).norm(), 1e-12 * st.s.norm()) << TypeParam::name;
  // Unpacking the state gives the point state's fields back.
  mgd::PointState back;
  kind.unpack(X, st.F, Mat3::Zero(), back);
  EXPECT_LE((back.Be - st.Be).norm(), 1e-15) << TypeParam::name;
}

/// The quotient's difference from the rate falls with dt at first order (or is at round-off) and is
/// small at dt = 1e-6 s: 1e-3 of the rate, where a wrong term is of the order of the rate itself.
template <class Kind>
void expectFirstOrderAgreement(const Kind& kind, double adot) {
  const TwoForms coarse = twoForms(kind, adot, 1e-5), fine = twoForms(kind, adot, 1e-6);
  auto check = [&](const Mat3& qc, const Mat3& rc, const Mat3& qf, const Mat3& rf, const char* what) {
    const double ec = (qc - rc).norm(), ef = (qf - rf).norm(), scale = rf.norm();
    EXPECT_LE(ef, 1e-3 * scale) << Kind::name << ": " << what;
    EXPECT_LE(ef, std::max(0.2 * ec, 1e-9 * scale)) << Kind::name << ": " << what << " (not first order: " << ec
                                                    << " at 1e-5 s, " << ef << " at 1e-6 s)";
  };
  check(coarse.squotient, coarse.srate, fine.squotient, fine.srate, "s'");
  check(coarse.Xquotient, coarse.Xrate, fine.Xquotient, fine.Xrate, "X'");
}

TYPED_TEST(ElasticityKind, RateFormIsTheLimitOfTheElasticPredictor) { expectFirstOrderAgreement(TypeParam{}, 0.0); }

TYPED_TEST(ElasticityKind, RateFormIsTheLimitOfThePlasticUpdate) {
  // A plastic rate whose relaxation (3G adot) is of the size of the elastic loading (2G |D'|).
  const double adot = 0.5;
  const TwoForms plastic = twoForms(TypeParam{}, adot, 1e-6), elastic = twoForms(TypeParam{}, 0.0, 1e-6);
  ASSERT_GT((plastic.srate - elastic.srate).norm(), 0.1 * elastic.srate.norm());  // the flow changes the rate
  expectFirstOrderAgreement(TypeParam{}, adot);
}

constexpr mgd::MaterialType kMGEOS = mgd::MaterialType::of<mgd::HypoelasticJaumann>();
constexpr mgd::MaterialType kHEMGEOS = mgd::MaterialType::of<mgd::NeoHookeanBbar>();

/// The material types are the variant's alternatives, in its order, each under its kind's nairnName, and
/// each selects its own kind.
template <std::size_t I = 0>
void expectTypeOfEachAlternative() {
  using Kind = std::variant_alternative_t<I, mgd::Elasticity>;
  const mgd::MaterialType t = mgd::MaterialType::of<Kind>();
  EXPECT_EQ(t.kind, I);
  EXPECT_EQ(mgd::kMaterialTypes[I].type, t);
  EXPECT_EQ(mgd::materialTypeName(t), Kind::nairnName);
  EXPECT_TRUE(std::holds_alternative<Kind>(mgd::makeElasticity(t, mgd::NairnConventions{}))) << Kind::name;
  if constexpr (I + 1 < std::variant_size_v<mgd::Elasticity>) expectTypeOfEachAlternative<I + 1>();
}

TEST(ElasticityComposition, MaterialTypesAreTheVariantsAlternatives) {
  EXPECT_EQ(std::size(mgd::kMaterialTypes), std::variant_size_v<mgd::Elasticity>);
  expectTypeOfEachAlternative();
  EXPECT_EQ(mgd::materialTypeName(kMGEOS), "MGEOSMaterial");
  EXPECT_EQ(mgd::materialTypeName(kHEMGEOS), "HEMGEOSMaterial");
  // HEMGEOSMaterial's EOS options (UJOption, Kmax) are its kind's only.
  EXPECT_FALSE(mgd::hasEosTensionOptions(kMGEOS));
  EXPECT_TRUE(mgd::hasEosTensionOptions(kHEMGEOS));
}

TEST(ElasticityComposition, EachMaterialTypeSelectsItsKindWithItsConventions) {
  const mgd::NairnConventions none, all = mgd::NairnConventions::all();
  EXPECT_TRUE(std::holds_alternative<mgd::HypoelasticJaumann>(mgd::makeElasticity(kMGEOS, none)));
  EXPECT_TRUE(std::holds_alternative<mgd::NeoHookeanBbar>(mgd::makeElasticity(kHEMGEOS, none)));
  const auto hypo = std::get<mgd::HypoelasticJaumann>(mgd::makeElasticity(kMGEOS, all));
  EXPECT_TRUE(hypo.kirchhoffDeviator && hypo.deltaFStrain && hypo.elasticOnlyF && hypo.usavg);
  EXPECT_TRUE(std::get<mgd::NeoHookeanBbar>(mgd::makeElasticity(kHEMGEOS, all)).headReturn);
  // The USAVG two-pass step is the 2015 hypoelastic code's; HEAD's hyperelastic update has none.
  EXPECT_TRUE(mgd::twoPassStep(mgd::makeElasticity(kMGEOS, all)));
  EXPECT_FALSE(mgd::twoPassStep(mgd::makeElasticity(kHEMGEOS, all)));
  EXPECT_FALSE(mgd::twoPassStep(mgd::makeElasticity(kMGEOS, none)));
  EXPECT_TRUE(mgd::carriesPlasticStrain(mgd::makeElasticity(kMGEOS, none)));
  EXPECT_FALSE(mgd::carriesPlasticStrain(mgd::makeElasticity(kHEMGEOS, none)));
  // Yield on ||tau'|| is the 2015 hypoelastic code's convention (kirchhoff) only.
  EXPECT_TRUE(mgd::yieldsOnKirchhoff(mgd::makeElasticity(kMGEOS, all)));
  EXPECT_FALSE(mgd::yieldsOnKirchhoff(mgd::makeElasticity(kMGEOS, none)));
  EXPECT_FALSE(mgd::yieldsOnKirchhoff(mgd::makeElasticity(kHEMGEOS, all)));
}

}  // namespace
