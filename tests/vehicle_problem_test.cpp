// Vehicle problem files (SPEC 10): a full file parsed field by field, the defaults ([plant]
// defaults to [model]), every class of bad input with its exact message, the
// scenario and plant draws (deterministic, inside their ranges), the per-channel view, the
// vehicle JSON forms, and the reference cases of /work/shared/reference/vehicle-cases.json
// (tests/support/vehicle-cases.json).

#include "dobtc/vehicle_problem.hpp"
#include "dobtc/vehicle_rollout.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dobtc/errors.hpp"
#include "dobtc/vehicle_json.hpp"

namespace dobtc {
namespace {

constexpr const char* kSource = "problems/vehicle/bad.toml";

/// Four channels with gains (lines 1-32 after `head`), then `extra`.
std::string Vehicle(const std::string& extra = "", const std::string& head = "") {
  std::string s = head;
  for (const char* c : {"roll", "pitch", "yaw", "altitude"}) {
    s += std::string("[vehicle.") + c + "]\nF = [4.0, 6.0]\n[vehicle." + c +
         ".gains]\ndelta1 = 5.0\ndelta2 = 0.1\nK = 25.0\nL = 12.0\n";
    s += std::string(c) == "yaw" ? "Gamma = [600.0, 20.0]\n" : "Gamma = [600.0, 20.0, 10.0]\n";
  }
  return s + extra;
}
const std::string kOneScenario = "[[scenario]]\nroll = { family = \"constant\", d0 = 0.1 }\n";

/// The message of the InputError that parsing `text` throws ("" and a failure if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseVehicleProblem(text, kSource);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InputError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected an InputError, parsed fine:\n" << text;
  return "";
}

/// Checks the message starts with "kSource:line: key: " and contains `fragment`.
void ExpectError(const std::string& text, int line, const std::string& key,
                 const std::string& fragment) {
  const std::string msg = ErrorOf(text);
  const std::string where = std::string(kSource) + ":" + std::to_string(line) + ": " + key + ": ";
  EXPECT_EQ(msg.rfind(where, 0), 0u) << "expected the prefix \"" << where << "\" in: " << msg;
  EXPECT_NE(msg.find(fragment), std::string::npos) << "expected \"" << fragment << "\" in: " << msg;
}

// --- valid files ------------------------------------------------------------------------------

TEST(VehicleProblemParse, FullFileGivesEveryField) {
  const std::string head = R"(name = "vehicle-full"
[model]
m = 0.5
Jr = 0
omega_max = 900
motor_tau = 0.01
[plant]
m = 0.55
Ixx = 5e-3
motor_tau = 0.03
[simulation]
h = 2e-4
T = 2
switch = "sat"
phi = 0.02
[vehicle]
rotors = "none"
)";
  const std::string extra = R"([vehicle.roll.search]
K = [1, 100]
[[scenario]]
roll = { family = "parabolic", d0 = [0.05, 0.1] }
yaw = { family = "chirp", A = 0.3 }
count = 3
seed = 9
[[scenario]]
[objective]
ITAE = 2
u_max_limit = "baseline"
rotor_sat_limit = 0.05
aggregate = "max"
[objective.altitude]
ISE = 1
tv_limit = 40
[uncertainty]
m = 0.15
Ixx = 0.2
k_thrust = 0.1
motor_tau = 0.01
count = 5
seed = 4
)";
  std::string text = Vehicle(extra, head);
  // The roll channel's reference as a sine, pitch's Fplus.
  text.replace(text.find("[vehicle.roll]\n") + 15, 0,
               "reference = { kind = \"sine\", amplitude = 0.1, frequency = 0.5 }\n");
  text.replace(text.find("[vehicle.pitch]\n") + 16, 0, "Fplus = [1.6, 0.8]\nreference = -0.2\n");
  const VehicleProblem p = ParseVehicleProblem(text, "problems/vehicle/full.toml");
  EXPECT_EQ(p.name, "vehicle-full");
  EXPECT_EQ(p.setup.model.body.m, 0.5);
  EXPECT_EQ(p.setup.model.body.Jr, 0.0);  // Jr = 0 is a vehicle without gyroscopic effect
  EXPECT_EQ(p.setup.model.omega_max, 900.0);
  EXPECT_EQ(p.setup.model.motor_tau, 0.01);
  EXPECT_EQ(p.setup.model.body.Ixx, QuadrotorParameters{}.Ixx);
  EXPECT_EQ(p.plant.body.m, 0.55);
  EXPECT_EQ(p.plant.body.Ixx, 5e-3);
  EXPECT_EQ(p.plant.motor_tau, 0.03);
  EXPECT_EQ(p.plant.omega_max, 900.0);  // from [model]
  EXPECT_EQ(p.plant.body.Jr, 0.0);      // from [model]
  EXPECT_EQ(p.setup.sim.h, 2e-4);
  EXPECT_EQ(p.setup.sim.T, 2.0);
  EXPECT_EQ(p.setup.sim.switch_function, SwitchFunction::kSat);
  EXPECT_EQ(p.setup.rotors, RotorMode::kNone);
  EXPECT_EQ(p.setup.channels[0].reference.kind, Reference::Kind::kSine);
  EXPECT_EQ(p.setup.channels[0].reference.amplitude, 0.1);
  ASSERT_TRUE(p.setup.channels[1].Fplus.has_value());
  EXPECT_EQ((*p.setup.channels[1].Fplus)[0], 1.6);
  EXPECT_EQ(p.setup.channels[1].reference.value, -0.2);
  EXPECT_EQ(p.setup.channels[2].reference.value, 0.3);    // the paper's yaw step
  EXPECT_EQ(p.setup.channels[3].reference.value, 25.0);   // the paper's altitude step (a descent)
  EXPECT_EQ(p.baseline.channel[2].Gamma, (std::vector<double>{600.0, 20.0}));
  ASSERT_TRUE(p.search[0].has_value());
  EXPECT_EQ(p.search[0]->K->hi, 100.0);
  EXPECT_FALSE(p.search[1].has_value());

  ASSERT_EQ(p.scenario_specs.size(), 2u);
  EXPECT_EQ(p.scenario_specs[0].count, 3);
  EXPECT_EQ(p.scenario_specs[0].seed, 9u);
  ASSERT_EQ(p.scenarios.size(), 4u);  // 3 + 1
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(p.scenarios[i].channel[0].has_value());
    EXPECT_GE(p.scenarios[i].channel[0]->d0, 0.05);
    EXPECT_LT(p.scenarios[i].channel[0]->d0, 0.1);
    EXPECT_EQ(p.scenarios[i].channel[0]->d1, 0.08);  // unset: the parabolic preset
    EXPECT_FALSE(p.scenarios[i].channel[1].has_value());
    EXPECT_EQ(p.scenarios[i].channel[2]->A, 0.3);
  }
  EXPECT_NE(p.scenarios[0].channel[0]->d0, p.scenarios[1].channel[0]->d0);
  for (int c = 0; c < kVehicleChannels; ++c) EXPECT_FALSE(p.scenarios[3].channel[c].has_value());

  using W = std::vector<std::pair<MetricId, double>>;
  EXPECT_EQ(p.objective.channel[0].weights, (W{{MetricId::kITAE, 2.0}}));
  EXPECT_EQ(p.objective.channel[3].weights, (W{{MetricId::kISE, 1.0}}));
  EXPECT_EQ(p.objective.channel[0].u_max_limit.kind, Limit::Kind::kBaseline);
  EXPECT_EQ(p.objective.channel[3].u_max_limit.kind, Limit::Kind::kBaseline);  // inherited
  EXPECT_EQ(p.objective.channel[0].tv_limit.kind, Limit::Kind::kNone);
  EXPECT_EQ(p.objective.channel[3].tv_limit.kind, Limit::Kind::kValue);
  EXPECT_EQ(p.objective.channel[3].tv_limit.value, 40.0);
  EXPECT_EQ(p.objective.aggregate, Aggregate::kMax);
  EXPECT_EQ(p.objective.channel[2].aggregate, Aggregate::kMax);
  EXPECT_EQ(p.objective.normalize, Normalize::kBaseline);  // the vehicle default
  EXPECT_EQ(p.objective.rotor_sat_limit.kind, Limit::Kind::kValue);
  EXPECT_EQ(p.objective.rotor_sat_limit.value, 0.05);

  ASSERT_TRUE(p.uncertainty.has_value());
  EXPECT_EQ(p.uncertainty->count, 5);
  ASSERT_TRUE(p.uncertainty->motor_tau.has_value());
  EXPECT_DOUBLE_EQ(p.uncertainty->motor_tau->lo, 0.02);
  EXPECT_DOUBLE_EQ(p.uncertainty->motor_tau->hi, 0.04);
  ASSERT_EQ(p.plants.size(), 5u);
  EXPECT_EQ(p.RolloutCount(), 20u);
}

TEST(VehicleProblemParse, DefaultsAreThePapersAndSpec10s) {
  const VehicleProblem p = ParseVehicleProblem(Vehicle(kOneScenario), "dir/hover.toml");
  EXPECT_EQ(p.name, "hover");  // the file's stem
  const QuadrotorParameters paper;
  EXPECT_EQ(p.setup.model.body.m, paper.m);
  EXPECT_EQ(p.setup.model.body.g, 9.81);
  EXPECT_EQ(p.setup.model.omega_max, 1000.0);
  EXPECT_EQ(p.setup.model.motor_tau, 0.0);
  EXPECT_EQ(p.setup.rotors, RotorMode::kMixer);
  EXPECT_EQ(p.setup.channels[0].reference.value, 0.4);
  EXPECT_EQ(p.setup.channels[1].reference.value, 0.5);
  EXPECT_FALSE(p.setup.channels[0].Fplus.has_value());
  EXPECT_EQ(p.setup.sim.h, 1e-4);
  EXPECT_EQ(p.setup.sim.T, 10.0);
  EXPECT_FALSE(p.uncertainty.has_value());
  ASSERT_EQ(p.plants.size(), 1u);
  EXPECT_EQ(p.plants[0].body.m, paper.m);
  EXPECT_EQ(p.objective.normalize, Normalize::kBaseline);
  EXPECT_EQ(p.objective.rotor_sat_limit.kind, Limit::Kind::kNone);
  using W = std::vector<std::pair<MetricId, double>>;
  EXPECT_EQ(p.objective.channel[3].weights, (W{{MetricId::kITAE, 1.0}, {MetricId::kEstRms, 1.0}}));
}

TEST(VehicleProblemParse, PlantKeysDefaultToTheModels) {
  const VehicleProblem p = ParseVehicleProblem(
      Vehicle(kOneScenario, "[model]\nm = 0.6\nk_thrust = 3e-6\nomega_max = 800\n"
                            "[plant]\nIxx = 6e-3\n"),
      kSource);
  EXPECT_EQ(p.plant.body.m, 0.6);
  EXPECT_EQ(p.plant.body.k_thrust, 3e-6);
  EXPECT_EQ(p.plant.omega_max, 800.0);
  EXPECT_EQ(p.plant.body.Ixx, 6e-3);
  EXPECT_EQ(p.setup.model.body.Ixx, QuadrotorParameters{}.Ixx);  // the model keeps its own
  EXPECT_EQ(p.plants[0].body.Ixx, 6e-3);
}

TEST(VehicleProblemParse, ChannelViewIsTheDecoupledProblemOfEachChannel) {
  const VehicleProblem p = ParseVehicleProblem(
      Vehicle("[vehicle.pitch.search]\nL = [1, 50]\n" + kOneScenario +
              "pitch = { family = \"ramp\" }\n[[scenario]]\n"),
      kSource);
  const Problem roll = p.ChannelView(0);
  EXPECT_EQ(roll.channel, Channel::kRoll);
  EXPECT_EQ(roll.name, "bad/roll");
  ASSERT_EQ(roll.scenarios.size(), 2u);
  EXPECT_EQ(roll.scenarios[0].d0, 0.1);
  EXPECT_EQ(roll.scenarios[1].d0, 0.0);  // no disturbance: d = 0
  const Problem pitch = p.ChannelView(1);
  EXPECT_EQ(pitch.scenarios[0].family, Family::kRamp);
  EXPECT_EQ(pitch.scenarios[0].d1, 0.03);
  ASSERT_TRUE(pitch.search.L.has_value());
  EXPECT_EQ(pitch.search.L->hi, 50.0);
  EXPECT_EQ(p.ChannelView(3).channel, Channel::kAltitude);
  EXPECT_EQ(p.ChannelView(3).objective.normalize, Normalize::kBaseline);
  EXPECT_EQ(p.ChannelView(2).baseline.Gamma.size(), 2u);
}

TEST(VehicleProblemParse, ChannelSetupIsTheChannelViewsLoop) {
  // The core's VehicleCase::ChannelSetup(c) (CheckVehicle's C1-C5, D1, D2) and io's
  // ChannelView(c).Setup() are one formula (MakeLoopSetup): every field, with a stated F+, a
  // sine reference, a model other than the paper's and a channel's sensors.
  std::string text = Vehicle(kOneScenario + "[vehicle.yaw.sensors]\ndelay = 10\n"
                                            "rate_cutoff = 150\nmatch_delay = true\n",
                             "[model]\nm = 0.5\nIxx = 6e-3\n[simulation]\nh = 2e-4\nT = 2\n"
                             "switch = \"sat\"\nphi = 0.02\n");
  text.replace(text.find("[vehicle.roll]\n") + 15, 0,
               "reference = { kind = \"sine\", offset = 0.05, amplitude = 0.1, frequency = 0.5 }\n");
  text.replace(text.find("[vehicle.pitch]\n") + 16, 0, "Fplus = [1.6, 0.8]\nreference = -0.2\n");
  const VehicleProblem p = ParseVehicleProblem(text, kSource);
  ASSERT_TRUE(p.setup.channels[1].Fplus.has_value());
  ASSERT_TRUE(p.setup.sensors[2].Active());
  for (int c = 0; c < kVehicleChannels; ++c) {
    SCOPED_TRACE(VehicleChannelName(c));
    const LoopSetup a = p.ChannelSetup(c), b = p.ChannelView(c).Setup();
    EXPECT_EQ(a.model.channel, b.model.channel);
    EXPECT_EQ(a.model.a, b.model.a);
    EXPECT_EQ(a.model.b, b.model.b);
    EXPECT_EQ(a.model.F11, b.model.F11);
    EXPECT_EQ(a.model.F21, b.model.F21);
    EXPECT_EQ(a.model.Fp1, b.model.Fp1);
    EXPECT_EQ(a.model.Fp2, b.model.Fp2);
    EXPECT_EQ(a.model.fplus_stated, b.model.fplus_stated);
    EXPECT_EQ(a.reference.kind, b.reference.kind);
    EXPECT_EQ(a.reference.value, b.reference.value);
    EXPECT_EQ(a.reference.offset, b.reference.offset);
    EXPECT_EQ(a.reference.amplitude, b.reference.amplitude);
    EXPECT_EQ(a.reference.frequency, b.reference.frequency);
    EXPECT_EQ(a.sim.h, b.sim.h);
    EXPECT_EQ(a.sim.T, b.sim.T);
    EXPECT_EQ(a.sim.quadrature, b.sim.quadrature);
    EXPECT_EQ(a.sim.window, b.sim.window);
    EXPECT_EQ(a.sim.switch_function, b.sim.switch_function);
    EXPECT_EQ(a.sim.phi, b.sim.phi);
    EXPECT_EQ(a.sensors.angle_noise, b.sensors.angle_noise);
    EXPECT_EQ(a.sensors.rate_noise, b.sensors.rate_noise);
    EXPECT_EQ(a.sensors.rate_bias, b.sensors.rate_bias);
    EXPECT_EQ(a.sensors.delay, b.sensors.delay);
    EXPECT_EQ(a.sensors.rate_cutoff, b.sensors.rate_cutoff);
    EXPECT_EQ(a.sensors.match_delay, b.sensors.match_delay);
  }
  EXPECT_TRUE(p.ChannelSetup(1).model.fplus_stated);
  EXPECT_EQ(p.ChannelSetup(1).model.Fp1, 1.6);
  EXPECT_EQ(p.ChannelSetup(2).sensors.delay, 10);
  EXPECT_EQ(p.ChannelSetup(0).reference.kind, Reference::Kind::kSine);
}

TEST(VehicleProblemParse, AnyProblemTellsChannelAndVehicleFilesApart) {
  const AnyProblem v = ParseAnyProblem(Vehicle(kOneScenario), kSource);
  EXPECT_TRUE(std::holds_alternative<VehicleProblem>(v));
  const AnyProblem c = ParseAnyProblem(
      "[[scenario]]\nfamily = \"constant\"\n[gains]\ndelta1 = 1.0\ndelta2 = 0.1\nK = 25.0\n"
      "L = 10.0\nGamma = [100.0]\n",
      kSource);
  EXPECT_TRUE(std::holds_alternative<Problem>(c));
}

// --- bad input: each class, with the exact message --------------------------------------------

TEST(VehicleProblemErrors, MissingChannelNamesIt) {
  std::string text = Vehicle(kOneScenario);
  const std::size_t yaw = text.find("[vehicle.yaw]");
  const std::size_t alt = text.find("[vehicle.altitude]");
  text.erase(yaw, alt - yaw);  // lines 15-21 gone; [vehicle] is implicit, line 1 its first child
  EXPECT_EQ(ErrorOf(text),
            std::string(kSource) +
                ":1: [vehicle.yaw]: missing: a vehicle needs all four channels [vehicle.roll], "
                "[vehicle.pitch], [vehicle.yaw], [vehicle.altitude], each with its "
                "[vehicle.<channel>.gains]");
  EXPECT_EQ(ErrorOf("[vehicle]\nrotors = \"mixer\"\n" + kOneScenario),
            std::string(kSource) +
                ":1: [vehicle.roll]: missing: a vehicle needs all four channels [vehicle.roll], "
                "[vehicle.pitch], [vehicle.yaw], [vehicle.altitude], each with its "
                "[vehicle.<channel>.gains]");
}

TEST(VehicleProblemErrors, PlantKeyThatDoesNotExist) {
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario, "[plant]\nm = 0.5\nmass = 0.5\n")),
            std::string(kSource) +
                ":3: [plant] mass: unknown key (expected m, g, l, Ixx, Iyy, Izz, Jr, k_thrust, "
                "b_drag, omega_max, motor_tau)");
}

TEST(VehicleProblemErrors, NegativeOmegaMaxOrMotorTau) {
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario, "[model]\nomega_max = -5\n")),
            std::string(kSource) + ":2: [model] omega_max: must be > 0 (got -5)");
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario, "[plant]\nmotor_tau = -0.02\n")),
            std::string(kSource) + ":2: [plant] motor_tau: must be >= 0 (got -0.02)");
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario, "[plant]\nomega_max = 0\n")),
            std::string(kSource) + ":2: [plant] omega_max: must be > 0 (got 0)");
}

TEST(VehicleProblemErrors, OmegaMaxWhoseSquareIsNoLimit) {
  // 1e308^2 = inf would clip nothing: refused, like anything above kMaxOmegaMax.
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario, "[model]\nomega_max = 1e308\n")),
            std::string(kSource) +
                ":2: [model] omega_max: must be <= 100000 rad/s (the rotors are clipped at "
                "omega_max^2, which must stay finite; got 1e+308)");
  EXPECT_NE(ErrorOf(Vehicle(kOneScenario, "[plant]\nomega_max = 2e5\n")).find("must be <= 100000"),
            std::string::npos);
  VehicleParameters v;
  v.omega_max = 1e9;
  EXPECT_THROW(ValidateVehicleParameters(v, "model"), std::invalid_argument);
  v.omega_max = kMaxOmegaMax;
  EXPECT_NO_THROW(ValidateVehicleParameters(v, "model"));
}

TEST(VehicleProblemErrors, UncertaintyHalfWidthOfOneOrMoreOnAPositiveParameter) {
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario + "[uncertainty]\nm = 0.1\nIxx = 1.0\ncount = 4\n")),
            std::string(kSource) +
                ":37: [uncertainty] Ixx: a relative half-width must be < 1 (Ixx is drawn in Ixx "
                "(1 +- w) and must stay > 0), got 1");
  ExpectError(Vehicle(kOneScenario + "[uncertainty]\nm = -0.1\ncount = 4\n"), 36,
              "[uncertainty] m", "must be >= 0 (got -0.1)");
  // motor_tau is absolute: its half-width may not take the lag below 0.
  ExpectError(Vehicle(kOneScenario + "[uncertainty]\nmotor_tau = 0.01\ncount = 4\n",
                      "[plant]\nmotor_tau = 0.005\n"),
              38, "[uncertainty] motor_tau", "must be <= it (a rotor lag is >= 0), got 0.01");
  ExpectError(Vehicle(kOneScenario + "[uncertainty]\nmotor_tau = [-0.01, 0.02]\ncount = 4\n"),
              36, "[uncertainty] motor_tau", "with lo >= 0");
  ExpectError(Vehicle(kOneScenario + "[uncertainty]\nmass = 0.1\ncount = 4\n"), 36,
              "[uncertainty] mass", "unknown key (expected a [plant] key (m, g,");
  ExpectError(Vehicle(kOneScenario + "[uncertainty]\nomega_max = 0.1\ncount = 4\n"), 36,
              "[uncertainty] omega_max", "has no effect: SPEC 10 clips the rotors at [model]");
  ExpectError(Vehicle(kOneScenario + "[uncertainty]\nm = 0.1\n"), 35, "[uncertainty] count",
              "missing (required");
}

TEST(VehicleProblemErrors, SizesAreCheckedBeforeAnythingIsAllocated) {
  ExpectError(Vehicle("[[scenario]]\ncount = 600000\n[[scenario]]\ncount = 600000\n"), 36,
              "[[scenario]] #2 count", "the scenarios add up to 1200000 rollouts, more than the "
                                       "1000000 allowed");
  ExpectError(Vehicle("[[scenario]]\ncount = 2000\n[uncertainty]\nm = 0.1\ncount = 1000\n"), 37,
              "[uncertainty] count", "1000 plants x 2000 scenarios = 2000000 rollouts, more "
                                     "than the 1000000 allowed");
  ExpectError(Vehicle("[[scenario]]\ncount = 0\n"), 34, "[[scenario]] #1 count",
              "must be in 1..1000000 (got 0)");
}

TEST(VehicleProblemErrors, OtherBadInputNamesFileLineAndKey) {
  // TOML itself rejects a table defined twice, at its line.
  EXPECT_EQ(ErrorOf(Vehicle(kOneScenario + "[vehicle.roll.gains]\n")).rfind(
                std::string(kSource) + ":35: invalid TOML: ", 0),
            0u);
  ExpectError(Vehicle(kOneScenario, "[vehicle]\nrotors = \"hex\"\n"), 2, "[vehicle] rotors",
              "unknown value \"hex\" (expected mixer | none)");
  std::string text = Vehicle(kOneScenario);
  text.replace(text.find("[vehicle.roll]\n") + 15, 0, "gain = 1\n");
  ExpectError(text, 2, "[vehicle.roll] gain",
              "unknown key (expected F, Fplus, reference, [vehicle.roll.gains], "
              "[vehicle.roll.search], [vehicle.roll.sensors])");
  text = Vehicle(kOneScenario);
  text.replace(text.find("[vehicle.pitch.gains]"), 21, "[vehicle.pitch.gain]");
  ExpectError(text, 11, "[vehicle.pitch] gain", "unknown key");
  text = Vehicle(kOneScenario);
  text.replace(text.find("K = 25.0"), 8, "K = \"big\"");
  ExpectError(text, 6, "[vehicle.roll.gains] K", "must be a number (got a string)");
  ExpectError(Vehicle("[[scenario]]\nroll = { family = \"ramp\", d2 = 1 }\n"), 34,
              "[[scenario]] #1 roll.d2", "is a parameter of parabolic, not of family \"ramp\"");
  ExpectError(Vehicle("[[scenario]]\nroll = { family = \"ramp\", count = 3 }\n"), 34,
              "[[scenario]] #1 roll.count", "belongs to the [[scenario]] itself");
  ExpectError(Vehicle("[[scenario]]\nrol = { family = \"ramp\" }\n"), 34, "[[scenario]] #1 rol",
              "unknown key (expected roll, pitch, yaw, altitude");
  ExpectError(Vehicle("[[scenario]]\nroll = 0.2\n"), 34, "[[scenario]] #1 roll",
              "must be a table { family = ..., its parameters } (got a float)");
  ExpectError(Vehicle(kOneScenario + "[objective]\nrotor_sat_limit = 1.5\n"), 36,
              "[objective] rotor_sat_limit", "must be a share of samples in [0, 1]");
  ExpectError(Vehicle(kOneScenario + "[objective.yaw]\naggregate = \"max\"\n"), 36,
              "[objective.yaw] aggregate", "unknown key (expected a metric (ISE");
  ExpectError(Vehicle(kOneScenario + "[vehicle.yaw.search]\nGamma = [[1, 2], [3, 4], [5, 6]]\n"),
              36, "[vehicle.yaw.search] Gamma",
              "must be an array of q + 1 = 2 [lo, hi] boxes (the length of "
              "[vehicle.yaw.gains] Gamma), got 3");
  ExpectError(Vehicle(kOneScenario, "[channel]\nname = \"roll\"\n"), 1, "[channel]",
              "unknown key (expected name, [model], [plant], [simulation], [vehicle]");
}

TEST(VehicleProblemErrors, EmptyScenarioListHasNoLine) {
  EXPECT_EQ(ErrorOf(Vehicle()),
            std::string(kSource) + ": [[scenario]]: an empty scenario list (add at least one "
                                   "[[scenario]]; one without channel tables is a rollout with "
                                   "d = 0)");
}

// --- draws ------------------------------------------------------------------------------------

TEST(VehicleDraws, PlantsAreDeterministicAndInsideTheirRanges) {
  VehicleParameters nominal;
  nominal.motor_tau = 0.03;
  ParameterUncertainty u;
  u.relative = {{"m", 0.15}, {"Ixx", 0.2}, {"Iyy", 0.2}, {"Izz", 0.2}, {"k_thrust", 0.1}};
  u.motor_tau = Range{0.02, 0.04};
  u.count = 200;
  u.seed = 11;
  const std::vector<VehicleParameters> a = DrawPlants(nominal, u);
  const std::vector<VehicleParameters> b = DrawPlants(nominal, u);
  ASSERT_EQ(a.size(), 200u);
  double m_lo = 1e9, m_hi = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].body.m, b[i].body.m);
    EXPECT_EQ(a[i].motor_tau, b[i].motor_tau);
    EXPECT_GE(a[i].body.m, nominal.body.m * 0.85);
    EXPECT_LE(a[i].body.m, nominal.body.m * 1.15);
    EXPECT_GE(a[i].body.Ixx, nominal.body.Ixx * 0.8);
    EXPECT_LE(a[i].body.Ixx, nominal.body.Ixx * 1.2);
    EXPECT_GE(a[i].body.k_thrust, nominal.body.k_thrust * 0.9);
    EXPECT_LE(a[i].body.k_thrust, nominal.body.k_thrust * 1.1);
    EXPECT_GE(a[i].motor_tau, 0.02);
    EXPECT_LT(a[i].motor_tau, 0.04);
    EXPECT_EQ(a[i].body.l, nominal.body.l);  // not uncertain: untouched
    EXPECT_EQ(a[i].omega_max, nominal.omega_max);
    m_lo = std::min(m_lo, a[i].body.m);
    m_hi = std::max(m_hi, a[i].body.m);
  }
  // 200 uniform draws cover most of the range (each end missed by 5% w.p. 0.9^200 ~ 7e-10).
  EXPECT_LT(m_lo, nominal.body.m * 0.86);
  EXPECT_GT(m_hi, nominal.body.m * 1.14);
  EXPECT_NE(a[0].body.Ixx, a[0].body.Iyy);  // independent draws
  u.seed = 12;
  EXPECT_NE(DrawPlants(nominal, u)[0].body.m, a[0].body.m);
}

TEST(VehicleDraws, TheFirstPlantDrawIsFixedBySplitMix64) {
  // The draw order is documented (UncertainKeys order, one SplitMix64 stream): pin it.
  VehicleParameters nominal;
  ParameterUncertainty u;
  u.relative = {{"m", 0.1}};
  u.seed = 3;
  SplitMix64 rng(3);
  const double expected = nominal.body.m * (1.0 + 0.1 * (2.0 * rng.Uniform() - 1.0));
  EXPECT_EQ(DrawPlants(nominal, u)[0].body.m, expected);
}

TEST(VehicleDraws, ScenarioChannelsDrawFromTheirOwnStreams) {
  VehicleScenarioSpec spec;
  ScenarioSpec s;
  s.family = Family::kConstant;
  s.d0 = {0.0, 1.0};
  spec.channel[0] = s;
  spec.channel[1] = s;
  spec.count = 50;
  spec.seed = 5;
  const std::vector<VehicleScenario> a = SampleVehicleScenarios(spec);
  const std::vector<VehicleScenario> b = SampleVehicleScenarios(spec);
  ASSERT_EQ(a.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].channel[0]->d0, b[i].channel[0]->d0);
    EXPECT_NE(a[i].channel[0]->d0, a[i].channel[1]->d0);
    EXPECT_GE(a[i].channel[0]->d0, 0.0);
    EXPECT_LT(a[i].channel[0]->d0, 1.0);
    EXPECT_FALSE(a[i].channel[2].has_value());
  }
}

// --- JSON -------------------------------------------------------------------------------------

TEST(VehicleJson, GainsRoundTripAndPartialFilesKeepTheOtherChannels) {
  const VehicleProblem p = ParseVehicleProblem(Vehicle(kOneScenario), kSource);
  const nlohmann::json j = nlohmann::json::parse(VehicleGainsToJson(p.baseline).dump());
  const VehicleGains back = VehicleGainsFromJson(j, "g.json", VehicleGains{});
  for (int c = 0; c < kVehicleChannels; ++c) EXPECT_EQ(back.channel[c], p.baseline.channel[c]);
  const nlohmann::json part = nlohmann::json::parse(
      R"({"yaw": {"delta1": 1, "delta2": 2, "K": 3, "L": 4, "Gamma": [5]}})");
  const VehicleGains g = VehicleGainsFromJson(part, "g.json", p.baseline);
  EXPECT_EQ(g.channel[2].K, 3.0);
  EXPECT_EQ(g.channel[0], p.baseline.channel[0]);
}

TEST(VehicleJson, BadGainsFilesNameTheChannelAndKey) {
  auto error = [](const char* text) {
    try {
      VehicleGainsFromJson(nlohmann::json::parse(text), "g.json", VehicleGains{});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("parsed");
  };
  EXPECT_EQ(error(R"({"roll": {"delta1": 1, "delta2": 2, "K": 3, "L": 4}})"),
            "g.json: roll.Gamma: missing");
  EXPECT_EQ(error(R"({"rol": {}})"), "g.json: rol: unknown key (expected roll, pitch, yaw, altitude)");
  EXPECT_EQ(error(R"({"delta1": 1, "delta2": 2, "K": 3, "L": 4, "Gamma": [1]})"),
            "g.json: is a channel gains file {delta1, ...}; a vehicle problem reads {\"roll\": "
            "{gains}, \"pitch\": ..., \"yaw\": ..., \"altitude\": ...}");
  EXPECT_EQ(error(R"({"pitch": 3})"), "g.json: pitch: gains must be a JSON object");
  EXPECT_EQ(error(R"({})"), "g.json: names no channel (expected roll, pitch, yaw, altitude)");
}

TEST(VehicleJson, MetricsFormIsSpec10s) {
  VehicleMetrics m;
  m.channel[1].ITAE = 0.5;
  m.rotor_sat_frac = 0.25;
  m.omega_peak = 900;
  const nlohmann::ordered_json j = VehicleMetricsToJson(m);
  EXPECT_EQ(j["channels"]["pitch"]["metrics"]["ITAE"], 0.5);
  EXPECT_EQ(j["channels"]["altitude"]["metrics"]["diverged"], false);
  EXPECT_EQ(j["vehicle"]["rotor_sat_frac"], 0.25);
  EXPECT_EQ(j["vehicle"]["omega_peak"], 900.0);
  EXPECT_EQ(j["vehicle"]["diverged"], false);
  EXPECT_FALSE(j["vehicle"].contains("diverged_at"));
}

// --- the reference cases ----------------------------------------------------------------------

nlohmann::json ReferenceCases() {
  std::ifstream in(std::string(DOBTC_SOURCE_DIR) + "/tests/support/vehicle-cases.json");
  EXPECT_TRUE(in.good());
  return nlohmann::json::parse(in);
}

TEST(VehicleReferenceCases, EveryTomlTextParses) {
  const nlohmann::json cases = ReferenceCases()["cases"];
  ASSERT_EQ(cases.size(), 3u);
  for (auto it = cases.begin(); it != cases.end(); ++it) {
    SCOPED_TRACE(it.key());
    const VehicleProblem p =
        ParseVehicleProblem(it.value()["toml"].get<std::string>(), it.key() + ".toml");
    EXPECT_EQ(p.name, it.key());
    ASSERT_EQ(p.scenarios.size(), 1u);
    ASSERT_EQ(p.plants.size(), 1u);
  }
  const VehicleProblem lag = ParseVehicleProblem(
      cases["gentle-mismatch-lag"]["toml"].get<std::string>(), "lag.toml");
  EXPECT_EQ(lag.setup.model.omega_max, 900.0);
  EXPECT_EQ(lag.plant.omega_max, 900.0);
  EXPECT_EQ(lag.plant.body.m, 0.44);
  EXPECT_EQ(lag.setup.model.body.m, 0.468);
  EXPECT_EQ(lag.plant.motor_tau, 0.015);
  EXPECT_EQ(lag.setup.sim.quadrature, Quadrature::kEuler);
  EXPECT_EQ(lag.scenarios[0].channel[2]->family, Family::kChirp);
}

}  // namespace
}  // namespace dobtc

namespace dobtc {
namespace {

TEST(VehicleProblemFile, EveryShippedVehicleProblemParses) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(DOBTC_SOURCE_DIR) +
                                                           "/problems/vehicle")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    const VehicleProblem p = LoadVehicleProblem(e.path().string());
    EXPECT_TRUE(std::holds_alternative<VehicleProblem>(LoadAnyProblem(e.path().string())));
    EXPECT_FALSE(p.scenarios.empty());
    ++n;
  }
  EXPECT_GE(n, 10);  // 8 paper-gains problems, hover-turn, robust-hover-turn
  const VehicleProblem robust = LoadVehicleProblem(std::string(DOBTC_SOURCE_DIR) +
                                                   "/problems/vehicle/robust-hover-turn.toml");
  ASSERT_EQ(robust.plants.size(), 8u);
  EXPECT_EQ(robust.RolloutCount(), 16u);
  for (const VehicleParameters& q : robust.plants) {
    EXPECT_GE(q.motor_tau, 0.02);
    EXPECT_LT(q.motor_tau, 0.04);
    EXPECT_GE(q.body.m, 0.468 * 0.85);
    EXPECT_LE(q.body.m, 0.468 * 1.15);
  }
  const VehicleProblem paper = LoadVehicleProblem(std::string(DOBTC_SOURCE_DIR) +
                                                  "/problems/vehicle/paper-parabolic-sat.toml");
  EXPECT_EQ(paper.setup.channels[3].reference.value, -25.0);  // the paper's 25 m, as a climb
  EXPECT_EQ(paper.baseline.channel[0].L, 50.0);               // Table 2, parabolic, sat
}

}  // namespace
}  // namespace dobtc
