// The criterion notes (criterion_notes.hpp): exact text for each kind of note, so that a change
// of wording or number format fails here (the `check` tables and JSON print these strings), and
// the numbers the core hands over reach the note.

#include "dobtc/criterion_notes.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "dobtc/problem.hpp"
#include "dobtc/stability.hpp"

namespace dobtc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Criterion Make(CriterionId id, double value = 0, double margin = 1) {
  Criterion c;
  c.id = id;
  c.value = value;
  c.margin = margin;
  c.holds = margin > 0;
  return c;
}

/// C5 for F = [4, 6] (the paper's roll F): the pseudo-inverse is [4, 6] / 52 = [1/13, 3/26].
Criterion C5(CriterionDetail::Fplus which, double Fp1, double Fp2) {
  Criterion c = Make(CriterionId::kC5, Fp1 * 4 + Fp2 * 6);
  c.detail.fplus = which;
  c.detail.F = {4, 6};
  c.detail.stated_fplus = {Fp1, Fp2};
  c.detail.pseudo_inverse = {4.0 / 52, 6.0 / 52};
  return c;
}

const std::string kC1Tail =
    "; eq. 6 as printed is misprinted; checked p(s) = s^{q+1} + Gamma_0 s^q + ... + Gamma_q "
    "(SPEC 3)";

TEST(CriterionNote, C1NamesTheVerdictAndTheMisprint) {
  Criterion c = Make(CriterionId::kC1);
  EXPECT_EQ(CriterionNote(c), "Hurwitz (Routh first column all > 0)" + kC1Tail);
  c.detail.hurwitz = CriterionDetail::Hurwitz::kNotHurwitz;
  c.detail.sign_changes = 2;
  EXPECT_EQ(CriterionNote(c),
            "not Hurwitz: 2 right-half-plane root(s) (Routh sign changes)" + kC1Tail);
  c.detail.hurwitz = CriterionDetail::Hurwitz::kRouthMarginal;
  EXPECT_EQ(CriterionNote(c),
            "marginal: a zero in the Routh first column (roots on the imaginary axis)" + kC1Tail);
  c.detail.hurwitz = CriterionDetail::Hurwitz::kRootOnAxis;
  c.detail.root_tolerance = 1e-12;
  EXPECT_EQ(CriterionNote(c), "marginal: a root with |Re| below 1e-12 x |root|" + kC1Tail);
}

TEST(CriterionNote, C2AndC3) {
  EXPECT_EQ(CriterionNote(Make(CriterionId::kC2)),
            "Gamma_bar = Gamma_0 - sum_{j>=1} Gamma_j^2 - 1/2 > 0 (eq. 22, 49, 53)");
  Criterion c = Make(CriterionId::kC3);
  c.detail.bound = 31250.5;
  EXPECT_EQ(CriterionNote(c), "K > (L^2 + 1)/2 = 31250.5 (eq. 25, 49, 53)");
}

TEST(CriterionNote, C4NamesTheSmallestAndEveryNonPositiveGain) {
  Criterion c = Make(CriterionId::kC4, -3, -3);
  c.detail.positivity = {50, 0, 25, -3, 200, 500, 10};  // delta1 .. eta, Gamma_0, Gamma_1
  c.detail.smallest = 3;
  c.detail.not_positive = {1, 3};
  const std::string head =
      "delta1, delta2, K, L, eta = delta1 F11 + delta2 F21, Gamma_j > 0 (eq. 12-14); smallest: ";
  EXPECT_EQ(CriterionNote(c), head + "L = -3; not positive: delta2 = 0, L = -3");
  c.detail.positivity = {50, 0.1, 25, 3, 200, 500, 10};
  c.detail.smallest = 1;
  c.detail.not_positive.clear();
  EXPECT_EQ(CriterionNote(c), head + "delta2 = 0.1");
  EXPECT_EQ(PositivityItemName(static_cast<std::size_t>(PositivityItem::kEta)), "eta");
  EXPECT_EQ(PositivityItemName(static_cast<std::size_t>(PositivityItem::kGamma0) + 1), "Gamma_1");
}

TEST(CriterionNote, C5ForEachKindOfFplus) {
  EXPECT_EQ(CriterionNote(C5(CriterionDetail::Fplus::kComputed, 4.0 / 52, 6.0 / 52)),
            "F+ = [1/13, 3/26] = [0.0769231, 0.115385], the pseudo-inverse of F = [4, 6] "
            "(F+ F = 1, eq. 54; the printed [1.6, 0.8] is not one)");
  EXPECT_EQ(CriterionNote(C5(CriterionDetail::Fplus::kPseudoInverse, 4.0 / 52, 6.0 / 52)),
            "stated F+ = [0.0769231, 0.115385] is the pseudo-inverse of F = [4, 6] "
            "(F+ F = 1, eq. 54)");
  EXPECT_EQ(CriterionNote(C5(CriterionDetail::Fplus::kLeftInverse, 0.25, 0)),
            "stated F+ = [0.25, 0] is a left inverse of F = [4, 6] (F+ F = 1, all the observer "
            "needs) but not the pseudo-inverse [1/13, 3/26] = [0.0769231, 0.115385] (eq. 54)");
  EXPECT_EQ(CriterionNote(C5(CriterionDetail::Fplus::kNotLeftInverse, 1.6, 0.8)),
            "stated F+ = [1.6, 0.8] is not the pseudo-inverse of F = [4, 6]: F+ F = 11.2 != 1; "
            "the pseudo-inverse is [1/13, 3/26] = [0.0769231, 0.115385] (eq. 54)");
  // F not integral: no fractions.
  Criterion c = C5(CriterionDetail::Fplus::kComputed, 0, 0);
  c.detail.F = {4.5, 6};
  c.detail.pseudo_inverse = {0.08, 6.0 / 56.25};
  EXPECT_EQ(CriterionNote(c),
            "F+ = [0.08, 0.106667], the pseudo-inverse of F = [4.5, 6] (F+ F = 1, eq. 54; the "
            "printed [1.6, 0.8] is not one)");
}

TEST(CriterionNote, C6ForChannelsAndTheVehicle) {
  using A = CriterionDetail::Attitude;
  Criterion c = Make(CriterionId::kC6, 0.4028, 1.168);
  c.detail.channel = Channel::kRoll;
  c.detail.attitude = A::kSimulated;
  c.detail.rollouts = 1;
  c.detail.T = 10;
  EXPECT_EQ(CriterionNote(c), "max |roll| = 0.4028 rad over 1 simulated scenario(s) (T = 10 s) "
                              "< pi/2 (Assumption 3)");
  c.detail.attitude = A::kDiverged;
  c.detail.diverged_scenario = 2;
  c.detail.diverged_family = Family::kRamp;
  c.detail.diverged_at = 0.0002;
  EXPECT_EQ(CriterionNote(c), "the rollout of scenario 2 (ramp) diverged at t = 0.0002 s, so "
                              "|roll| < pi/2 fails (Assumption 3)");
  c.detail.channel = Channel::kYaw;
  c.detail.attitude = A::kDecoupled;
  EXPECT_EQ(CriterionNote(c), "decoupled mode: roll and pitch stay 0 in the yaw channel, so "
                              "|roll|, |pitch| < pi/2 holds (Assumption 3; not simulated)");

  Criterion v = Make(CriterionId::kC6, 1902.92, -1901.35);
  v.detail.attitude = A::kVehicleSimulated;
  v.detail.rollouts = 1;
  v.detail.T = 10;
  v.detail.rotors = RotorMode::kMixer;
  EXPECT_EQ(CriterionNote(v), "max |roll|, |pitch| = 1902.92 rad over 1 vehicle rollout(s) "
                              "(T = 10 s, coupled, mixer rotors) >= pi/2 (Assumption 3)");
  v.detail.attitude = A::kVehicleDiverged;
  v.detail.plants = 3;
  v.detail.diverged_scenario = 1;
  v.detail.diverged_plant = 2;
  v.detail.diverged_at = 1.599;
  EXPECT_EQ(CriterionNote(v), "the vehicle rollout of scenario 1 on plant 2 diverged at "
                              "t = 1.599 s, so |roll|, |pitch| < pi/2 fails (Assumption 3)");
  v.detail.plants = 1;  // one plant: no plant named
  EXPECT_EQ(CriterionNote(v), "the vehicle rollout of scenario 1 diverged at t = 1.599 s, so "
                              "|roll|, |pitch| < pi/2 fails (Assumption 3)");
}

TEST(CriterionNote, D1AndD2) {
  Criterion d1 = Make(CriterionId::kD1);
  d1.detail.switch_function = SwitchFunction::kSgn;
  d1.detail.h = 1e-4;
  EXPECT_EQ(CriterionNote(d1),
            "sampled reaching law (not in the paper): K h < 2 for sgn, h = 0.0001");
  d1.detail.switch_function = SwitchFunction::kTanh;
  d1.detail.phi = 0.01;
  EXPECT_EQ(CriterionNote(d1), "sampled reaching law (not in the paper): (K + L/phi) h < 2 for "
                               "tanh, h = 0.0001, phi = 0.01");
  Criterion d2 = Make(CriterionId::kD2);
  d2.detail.quadrature = Quadrature::kTrapezoid;
  d2.detail.h = 1e-4;
  EXPECT_EQ(CriterionNote(d2), "spectral radius of the sampled observer's error map < 1 at "
                               "h = 0.0001 (not in the paper; Euler z + trapezoid: 1-step map)");
  d2.detail.quadrature = Quadrature::kSimpson;
  d2.detail.marginal = true;
  EXPECT_EQ(CriterionNote(d2),
            "marginal (radius 1 to rounding): spectral radius of the sampled observer's error "
            "map < 1 at h = 0.0001 (not in the paper; Euler z + simpson: 2-step (even/odd) map, "
            "radius square-rooted)");
}

TEST(CriterionNote, TheCoreHandsOverTheNumbersANoteNeeds) {
  // roll-ramp-sat: K = 25, L = 250, F = [4, 6], no F+ stated, sat, h = 1e-4, phi = 0.01.
  const Problem p =
      LoadProblem(std::string(DOBTC_SOURCE_DIR) + "/problems/paper/roll-ramp-sat.toml");
  const StabilityReport r = CheckGains(p.Setup(), p.baseline);
  EXPECT_EQ(CriterionNote(*r.Find(CriterionId::kC3)), "K > (L^2 + 1)/2 = 31250.5 (eq. 25, 49, 53)");
  EXPECT_EQ(CriterionNote(*r.Find(CriterionId::kC5)),
            "F+ = [1/13, 3/26] = [0.0769231, 0.115385], the pseudo-inverse of F = [4, 6] "
            "(F+ F = 1, eq. 54; the printed [1.6, 0.8] is not one)");
  EXPECT_EQ(CriterionNote(*r.Find(CriterionId::kD1)), "sampled reaching law (not in the paper): "
                                                      "(K + L/phi) h < 2 for sat, h = 0.0001, "
                                                      "phi = 0.01");
}

TEST(CriteriaToJson, WritesTheNoteAndNullForNonFiniteNumbers) {
  Criterion c = Make(CriterionId::kC6, kInf, -kInf);
  c.detail.attitude = CriterionDetail::Attitude::kDiverged;
  c.detail.diverged_family = Family::kChirp;
  c.detail.diverged_at = 0.5;
  const nlohmann::ordered_json j = CriteriaToJson({c, Make(CriterionId::kC2, 2.5, 2.5)});
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].dump(), R"x({"id":"C6","holds":false,"value":null,"margin":null,"note":)x"
                         R"x("the rollout of scenario 0 (chirp) diverged at t = 0.5 s, so |roll| )x"
                         R"x(< pi/2 fails (Assumption 3)"})x");
  EXPECT_EQ(j[1]["value"], 2.5);
  EXPECT_EQ(j[1]["note"], CriterionNote(Make(CriterionId::kC2)));
}

}  // namespace
}  // namespace dobtc
