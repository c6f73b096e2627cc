#include "config/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace fwuav {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Writes `text` to a fresh file in the test's temporary directory and returns its path.
std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "fwuav_config_test_" + name;
  std::ofstream(path) << text;
  return path;
}

// The message of the ConfigError that `load` throws ("" if it throws none).
template <typename F>
std::string ErrorOf(F load) {
  try {
    load();
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

std::string SetError(const std::vector<std::string>& overrides) {
  return ErrorOf([&] { LoadConfig(std::nullopt, overrides); });
}

std::string TomlError(const std::string& name, const std::string& toml) {
  const std::string path = WriteFile(name, toml);
  return ErrorOf([&] { LoadConfig(path, {}); });
}

// A value different from the default for every key, all together still valid.
const std::vector<std::string>& EveryKeyChanged() {
  static const std::vector<std::string> overrides = {
      "trial.uav_density_per_km2=0.5",
      "trial.user_density_per_km2=12.5",
      "trial.kmeans_max_iterations=77",
      "trial.neighbours=4",
      "trial.max_redraws=9",
      "trial.users=thomas",
      "trial.cluster_density_per_km2=0.25",
      "trial.cluster_sigma_m=80",
      "flight.timestep_s=1.5",
      "flight.steps=120",
      "flight.radius_min_m=40",
      "flight.radius_max_m=900.25",
      "flight.height_min_m=30",
      "flight.height_max_m=250",
      "flight.radius_step_m=12.5",
      "flight.height_step_m=2.5",
      "flight.initial_height_m=120",
      "channel.tx_power_w=0.5",
      "channel.near_field_loss_db=-40.1",
      "channel.pathloss_exponent=2.5",
      "channel.noise_power_w=1.1e-13",
      "channel.bandwidth_hz=10e6",
      "channel.beamwidth_deg=45",
      "channel.gain_slope_db=11",
      "channel.gain_floor_db=25",
      "fixed_wing.c1=0.001",
      "fixed_wing.c2=2000",
      "fixed_wing.gravity_mps2=9.81",
      "hover.mass_kg=5",
      "hover.rotors=6",
      "hover.rotor_radius_m=0.3",
      "hover.air_density_kgpm3=1.2",
      "hover.gravity_mps2=9.81",
      "ddqn.trunk_layers=128,32",
      "ddqn.value_layers=[16]",
      "ddqn.advantage_layers=[32, 8, 4]",
      "ddqn.relu_stream_outputs=true",
      "ddqn.state_stack=2",
      "ddqn.communication=false",
      "ddqn.decision_order=fixed",
      "ddqn.reward=difference",
      "ddqn.shared_parameters=true",
      "ddqn.shared_updates=per-agent",
      "ddqn.action_repeat=2",
      "ddqn.learning_rate=1e-3",
      "ddqn.adam_beta1=0.8",
      "ddqn.adam_beta2=0.99",
      "ddqn.adam_epsilon=1e-8",
      "ddqn.discount=0.9",
      "ddqn.n_step=3",
      "ddqn.batch_size=64",
      "ddqn.replay_capacity=2000",
      "ddqn.warmup_transitions=200",
      "ddqn.target_period=50",
      "ddqn.target_tau=0.005",
      "ddqn.loss=huber",
      "ddqn.name=ddqn-fixture-2",
      "ddqn.huber_delta=2",
      "ddqn.epsilon_start=0.9",
      "ddqn.epsilon_decay=0.999",
      "ddqn.epsilon_min=0.01",
      "ddqn.action_encoding=one-hot",
      "mobility.model=random-waypoint",
      "mobility.speed_min_mps=10",
      "mobility.speed_max_mps=20",
      "mobility.pause_s=4",
      "oracle.rounds=5",
      "oracle.restarts=2",
      "oracle.refine=climb",
      "sweep.uavs=3:9:3",
      "sweep.train_episodes=7",
      "sweep.eval_episodes=8",
      "sweep.seeds=2",
      "sweep.seed=18446744073709551615",  // beyond TOML's integers: written as a string
      "sweep.log_steps_uavs=3",
      "sweep.log_steps_episodes=2",
      "sweep.oracle_trials=5",
      "sweep.learners=ddqn, improved,my file.toml",
      "sweep.world=hotspots",
  };
  return overrides;
}

// The channel keys that EveryKeyChanged cannot change with the paper's law keys (a §11 model
// refuses c and alpha away from their defaults, the isotropic antenna the cone's keys): a value
// different from the default for each, all together valid.
const std::vector<std::string>& EveryChannelModelKeyChanged() {
  static const std::vector<std::string> overrides = {
      "channel.model=al-hourani",  "channel.environment=dense-urban",
      "channel.antenna=isotropic", "channel.carrier_ghz=3.5",
      "channel.los=sampled",       "channel.decorrelation_m=20",
  };
  return overrides;
}

void ExpectSameConfig(const Config& a, const Config& b) {
  for (const std::string& key : ConfigKeys()) {
    EXPECT_EQ(GetConfigValue(a, key), GetConfigValue(b, key)) << key;
  }
}

// ---------------------------------------------------------------------------------------
// Defaults and precedence.

TEST(ConfigTest, DefaultsAreTheSpecValues) {
  const Config c = LoadConfig(std::nullopt, {});
  EXPECT_EQ(c.trial.uav_density_per_km2, 0.2);
  EXPECT_EQ(c.trial.user_density_per_km2, 10.0);
  EXPECT_EQ(c.trial.neighbours, 6);
  EXPECT_EQ(c.flight.timestep_s, 2.0);
  EXPECT_EQ(c.flight.steps, 250);
  EXPECT_EQ(c.flight.radius_min_m, 50.0);
  EXPECT_EQ(c.flight.radius_max_m, 1000.0);
  EXPECT_EQ(c.flight.height_min_m, 20.0);
  EXPECT_EQ(c.flight.height_max_m, 300.0);
  EXPECT_EQ(c.flight.radius_step_m, 10.0);
  EXPECT_EQ(c.flight.height_step_m, 5.0);
  EXPECT_EQ(c.flight.initial_height_m, 100.0);
  EXPECT_EQ(c.channel.tx_power_w, 1.0);
  EXPECT_EQ(c.channel.near_field_loss_db, -38.4);
  EXPECT_EQ(c.channel.pathloss_exponent, 2.1);
  EXPECT_EQ(c.channel.noise_power_w, 8e-13);
  EXPECT_EQ(c.channel.bandwidth_hz, 20e6);
  EXPECT_EQ(c.channel.beamwidth_deg, 30.0);
  EXPECT_EQ(c.fixed_wing.c1, 9.26e-4);
  EXPECT_EQ(c.fixed_wing.c2, 2250.0);
  EXPECT_EQ(c.fixed_wing.gravity_mps2, 9.8);
  EXPECT_EQ(c.hover.mass_kg, 10.0);
  EXPECT_EQ(c.hover.rotors, 4);
  EXPECT_EQ(c.hover.rotor_radius_m, 0.25);
  EXPECT_EQ(c.hover.air_density_kgpm3, 1.225);
  EXPECT_EQ(c.ddqn.trunk_layers, (std::vector<int>{64, 64, 64, 64}));
  EXPECT_EQ(c.ddqn.value_layers, (std::vector<int>{64, 64}));
  EXPECT_EQ(c.ddqn.advantage_layers, (std::vector<int>{64, 64}));
  EXPECT_FALSE(c.ddqn.relu_stream_outputs);
  EXPECT_EQ(c.ddqn.state_stack, 4);
  EXPECT_EQ(c.ddqn.decision_order, DecisionOrder::kRandom);
  EXPECT_FALSE(c.ddqn.shared_parameters);
  EXPECT_EQ(c.ddqn.learning_rate, 5e-5);
  EXPECT_EQ(c.ddqn.discount, 0.1);
  EXPECT_EQ(c.ddqn.batch_size, 1000);
  EXPECT_EQ(c.ddqn.replay_capacity, 5000);
  EXPECT_EQ(c.ddqn.target_period, 1000);
  EXPECT_EQ(c.ddqn.target_tau, 0.0);
  EXPECT_EQ(c.ddqn.n_step, 1);
  EXPECT_EQ(c.ddqn.action_repeat, 1);
  EXPECT_EQ(c.ddqn.shared_updates, SharedUpdates::kOne);
  EXPECT_EQ(c.ddqn.loss, LossKind::kMse);
  EXPECT_EQ(c.ddqn.epsilon_start, 1.0);
  EXPECT_EQ(c.ddqn.epsilon_decay, 0.99995);
  EXPECT_EQ(c.ddqn.epsilon_min, 0.001);
}

TEST(ConfigTest, UsersDefaultToThePaperPppAndHotspotKeysToSpec) {
  const Config c;
  EXPECT_EQ(c.trial.users, UserModel::kPpp);
  EXPECT_EQ(GetConfigValue(c, "trial.users"), "ppp");
  EXPECT_EQ(c.trial.cluster_density_per_km2, 0.5);
  EXPECT_EQ(c.trial.cluster_sigma_m, 100.0);
  EXPECT_EQ(c.sweep.world, "");
  const Config t = LoadConfig(std::nullopt, {"trial.users=thomas", "trial.cluster_sigma_m=50",
                                             "trial.cluster_density_per_km2=2"});
  EXPECT_EQ(t.trial.users, UserModel::kThomas);
  EXPECT_EQ(t.trial.cluster_sigma_m, 50.0);
  EXPECT_EQ(t.trial.cluster_density_per_km2, 2.0);
}

TEST(ConfigTest, ChannelModelKeysDefaultToThePapersWorld) {
  const Config c;
  EXPECT_EQ(c.channel.model, ChannelModel::kPaper);
  EXPECT_EQ(c.channel.environment, AlHouraniEnvironment::kUrban);
  EXPECT_EQ(c.channel.antenna, AntennaPattern::kCone);
  EXPECT_EQ(c.channel.carrier_ghz, 2.0);
  EXPECT_EQ(c.channel.los, LosMode::kDbMean);
  EXPECT_EQ(GetConfigValue(c, "channel.model"), "paper");
  EXPECT_EQ(GetConfigValue(c, "channel.environment"), "urban");
  EXPECT_EQ(GetConfigValue(c, "channel.antenna"), "cone");
  EXPECT_EQ(GetConfigValue(c, "channel.carrier_ghz"), "2.0");
  EXPECT_EQ(GetConfigValue(c, "channel.los"), "db-mean");
  // Every name reads and writes back.
  for (const char* model : {"paper", "al-hourani", "3gpp-uma-av", "3gpp-umi-av"}) {
    EXPECT_EQ(GetConfigValue(LoadConfig(std::nullopt, {std::string("channel.model=") + model}),
                             "channel.model"),
              model);
  }
  for (const char* env : {"suburban", "urban", "dense-urban", "highrise-urban"}) {
    const Config a = LoadConfig(
        std::nullopt, {"channel.model=al-hourani", std::string("channel.environment=") + env});
    EXPECT_EQ(GetConfigValue(a, "channel.environment"), env);
  }
  const Config u =
      LoadConfig(std::nullopt, {"channel.model=3gpp-umi-av", "channel.los=power-mean",
                                "channel.carrier_ghz=0.5", "channel.antenna=isotropic"});
  EXPECT_EQ(u.channel.model, ChannelModel::kUmiAv);
  EXPECT_EQ(u.channel.los, LosMode::kPowerMean);
  EXPECT_EQ(u.channel.carrier_ghz, 0.5);
  EXPECT_EQ(u.channel.antenna, AntennaPattern::kIsotropic);
  EXPECT_EQ(LoadConfig(std::nullopt, {"channel.model=3gpp-uma-av", "channel.carrier_ghz=100"})
                .channel.carrier_ghz,
            100.0);
  // The antenna applies to every model, the paper's too.
  EXPECT_EQ(LoadConfig(std::nullopt, {"channel.antenna=isotropic"}).channel.antenna,
            AntennaPattern::kIsotropic);
  // "Set" means "differs from the default" (as the hotspot keys): a default value is accepted.
  EXPECT_NO_THROW(LoadConfig(
      std::nullopt, {"channel.carrier_ghz=2", "channel.los=db-mean", "channel.environment=urban"}));
  EXPECT_NO_THROW(
      LoadConfig(std::nullopt, {"channel.model=3gpp-uma-av", "channel.pathloss_exponent=2.1",
                                "channel.near_field_loss_db=-38.4"}));
  EXPECT_NO_THROW(
      LoadConfig(std::nullopt, {"channel.antenna=isotropic", "channel.beamwidth_deg=30"}));
  // The same rules for a TOML file.
  EXPECT_THAT(TomlError("env_paper.toml", "[channel]\nenvironment = \"dense-urban\"\n"),
              HasSubstr("channel.environment = 'dense-urban' applies only to channel.model = "
                        "'al-hourani', not channel.model = 'paper'"));
  EXPECT_THAT(TomlError("los_typo.toml", "[channel]\nmodel = \"al-hourani\"\nlos = \"power\"\n"),
              HasSubstr("los_typo.toml:3:7: channel.los = 'power': must be one of db-mean, "
                        "power-mean, sampled"));
}

// ---------------------------------------------------------------------------------------
// Named worlds.

TEST(WorldTest, TheBuiltInWorldsAreHotspotsAndPaper) {
  EXPECT_EQ(WorldNames(),
            (std::vector<std::string>{"dense-urban", "hotspots", "paper", "uma-av-sampled", "urban",
                                      "urban-hotspots", "urban-power"}));
  EXPECT_TRUE(IsWorld("paper"));
  EXPECT_TRUE(IsWorld("my.toml"));
  EXPECT_FALSE(IsWorld("mars"));
  EXPECT_FALSE(WorldText("mars").has_value());
}

TEST(WorldTest, PaperIsTheDefaultsAndHotspotsOnlyMovesTheUsers) {
  const nlohmann::json defaults = ConfigToJson(Config{});
  EXPECT_EQ(ConfigToJson(LoadConfig(std::nullopt, {}, {}, "paper")), defaults);
  const Config h = LoadConfig(std::nullopt, {}, {}, "hotspots");
  EXPECT_EQ(h.trial.users, UserModel::kThomas);
  EXPECT_EQ(h.trial.cluster_density_per_km2, 0.5);
  EXPECT_EQ(h.trial.cluster_sigma_m, 100.0);
  nlohmann::json j = ConfigToJson(h);
  j["trial"]["users"] = "ppp";
  EXPECT_EQ(j, defaults);  // the paper's channel and everything else
}

TEST(WorldTest, TheUrbanWorldsSetOnlyTheAlHouraniChannelAndTheirUsers) {
  const nlohmann::json defaults = ConfigToJson(Config{});
  struct Expected {
    const char* world;
    AlHouraniEnvironment environment;
    LosMode los;
    bool thomas;
  };
  for (const Expected& e :
       {Expected{"urban", AlHouraniEnvironment::kUrban, LosMode::kDbMean, false},
        Expected{"urban-power", AlHouraniEnvironment::kUrban, LosMode::kPowerMean, false},
        Expected{"dense-urban", AlHouraniEnvironment::kDenseUrban, LosMode::kDbMean, false},
        Expected{"urban-hotspots", AlHouraniEnvironment::kUrban, LosMode::kDbMean, true}}) {
    const Config c = LoadConfig(std::nullopt, {}, {}, e.world);
    EXPECT_EQ(c.channel.model, ChannelModel::kAlHourani) << e.world;
    EXPECT_EQ(c.channel.environment, e.environment) << e.world;
    EXPECT_EQ(c.channel.los, e.los) << e.world;
    EXPECT_EQ(c.trial.users, e.thomas ? UserModel::kThomas : UserModel::kPpp) << e.world;
    // Nothing else moves: the paper's antenna, f_c, power, noise, band and everything else.
    nlohmann::json j = ConfigToJson(c);
    for (const char* key : {"model", "environment", "los"})
      j["channel"][key] = defaults["channel"][key];
    j["trial"] = defaults["trial"];
    EXPECT_EQ(j, defaults) << e.world;
    EXPECT_THAT(std::string(*WorldText(e.world)), HasSubstr("Al-Hourani")) << e.world;
  }
  // --set channel.model=paper after urban is the paper's world again (urban's other keys are
  // the defaults); after urban-power the power mean no longer applies.
  EXPECT_EQ(ConfigToJson(LoadConfig(std::nullopt, {"channel.model=paper"}, {}, "urban")), defaults);
  EXPECT_THAT(ErrorOf([] { LoadConfig(std::nullopt, {"channel.model=paper"}, {}, "urban-power"); }),
              HasSubstr("channel.los = 'power-mean' applies only to channel.model = 'al-hourani'"));
}

TEST(WorldTest, UmaAvSampledSetsOnlyTheModelAndTheSampledLosAndSaysItIsAStressTest) {
  const nlohmann::json defaults = ConfigToJson(Config{});
  const Config c = LoadConfig(std::nullopt, {}, {}, "uma-av-sampled");
  EXPECT_EQ(c.channel.model, ChannelModel::kUmaAv);
  EXPECT_EQ(c.channel.los, LosMode::kSampled);
  EXPECT_EQ(c.channel.decorrelation_m, 50.0);
  nlohmann::json j = ConfigToJson(c);
  for (const char* key : {"model", "los"}) j["channel"][key] = defaults["channel"][key];
  EXPECT_EQ(j, defaults);
  const std::string text(*WorldText("uma-av-sampled"));
  EXPECT_THAT(text, HasSubstr("STRESS TEST"));
  EXPECT_THAT(text, HasSubstr("reciprocity"));
  // The cell size may be set with it; sampled still needs a §11 model.
  EXPECT_EQ(LoadConfig(std::nullopt, {"channel.decorrelation_m=20"}, {}, "uma-av-sampled")
                .channel.decorrelation_m,
            20.0);
  EXPECT_THAT(
      ErrorOf([] { LoadConfig(std::nullopt, {"channel.model=paper"}, {}, "uma-av-sampled"); }),
      HasSubstr("channel.los = 'sampled' applies only to channel.model = 'al-hourani'"));
}

TEST(WorldTest, TheWorldGoesOverThePresetAndUnderSet) {
  const std::string quick(*PresetText("quick"));
  const Config c = LoadConfigText(quick, "configs/quick.toml", {}, {"sweep"}, "hotspots");
  EXPECT_EQ(c.trial.users, UserModel::kThomas);
  EXPECT_EQ(c.ddqn.batch_size, 64);  // quick's
  const std::string file = "[trial]\nusers = \"thomas\"\ncluster_sigma_m = 50\n";
  EXPECT_EQ(LoadConfigText(file, "f.toml", {}, {}, "hotspots").trial.cluster_sigma_m, 100.0);
  EXPECT_EQ(LoadConfigText(file, "f.toml", {"trial.cluster_sigma_m=70"}, {}, "hotspots")
                .trial.cluster_sigma_m,
            70.0);
  // --set after the world may also undo it.
  EXPECT_EQ(LoadConfig(std::nullopt, {"trial.users=ppp"}, {}, "hotspots").trial.users,
            UserModel::kPpp);
}

TEST(WorldTest, SweepWorldArrivesAsAnOverrideOrFromTheFile) {
  // `fwuav sweep --world hotspots` is the override sweep.world=hotspots: over the file.
  const std::string file = "[trial]\nusers = \"thomas\"\ncluster_sigma_m = 50\n";
  const Config over = LoadConfigText(file, "f.toml", {"sweep.world=hotspots"});
  EXPECT_EQ(over.sweep.world, "hotspots");
  EXPECT_EQ(over.trial.cluster_sigma_m, 100.0);
  // A world named in the file's own [sweep] table goes under the file's tables.
  const Config under = LoadConfigText(
      "[sweep]\nworld = \"hotspots\"\n[trial]\ncluster_sigma_m = 50\n", "g.toml", {});
  EXPECT_EQ(under.sweep.world, "hotspots");
  EXPECT_EQ(under.trial.users, UserModel::kThomas);
  EXPECT_EQ(under.trial.cluster_sigma_m, 50.0);
  // ... and is skipped with the table by train, simulate and evaluate.
  EXPECT_EQ(LoadConfigText("[sweep]\nworld = \"hotspots\"\n", "g.toml", {}, {"sweep"}).trial.users,
            UserModel::kPpp);
  // A written configuration reads back as it was, its world included.
  const Config every = LoadConfig(std::nullopt, EveryKeyChanged());
  const std::string path = WriteFile("world_round_trip.toml", ConfigToToml(every));
  ExpectSameConfig(LoadConfig(path, {}), every);
}

TEST(WorldTest, BadWorldsAreOneLineErrors) {
  const std::string unknown = ErrorOf([] { LoadConfig(std::nullopt, {}, {}, "mars"); });
  EXPECT_EQ(unknown,
            "config: --world = 'mars': unknown world; expected one of dense-urban, hotspots, "
            "paper, uma-av-sampled, urban, urban-hotspots, urban-power "
            "(configs/worlds/NAME.toml) or a FILE.toml");
  EXPECT_THAT(SetError({"sweep.world=mars"}),
              HasSubstr("sweep.world = 'mars': unknown world; expected one of dense-urban, "
                        "hotspots, paper, uma-av-sampled, urban, urban-hotspots, urban-power"));
  const std::string bad =
      WriteFile("bad_world.toml", "[trial]\nusers = \"thomas\"\n[ddqn]\nbatch_size = 8\n");
  const std::string message = ErrorOf([&] { LoadConfig(std::nullopt, {}, {}, bad); });
  EXPECT_THAT(message, HasSubstr(bad + ":3:2: [ddqn]: a world may set only [channel] and [trial]"));
  EXPECT_EQ(message.find('\n'), std::string::npos);
  const std::string sweep_table = WriteFile("sweep_world.toml", "[sweep]\nseeds = 2\n");
  EXPECT_THAT(ErrorOf([&] { LoadConfig(std::nullopt, {}, {}, sweep_table); }),
              HasSubstr("[sweep]: a world may set only [channel] and [trial]"));
  // A world file's own keys are checked like any other file's.
  const std::string typo = WriteFile("typo_world.toml", "[trial]\nuser = \"thomas\"\n");
  EXPECT_THAT(ErrorOf([&] { LoadConfig(std::nullopt, {}, {}, typo); }),
              HasSubstr("unknown key 'trial.user' (did you mean 'trial.users'?)"));
  const std::string good = WriteFile("good_world.toml", "[trial]\ncluster_sigma_m = 40\n");
  EXPECT_THAT(ErrorOf([&] { LoadConfig(std::nullopt, {}, {}, good); }),
              HasSubstr("trial.cluster_sigma_m = 40.0 applies only to trial.users = 'thomas'"));
}

TEST(ConfigTest, TomlFileOverridesDefaults) {
  const std::string path = WriteFile("file.toml", R"(
[channel]
bandwidth_hz = 10e6
pathloss_exponent = 3   # an integer is fine for a number
[flight]
steps = 100
[ddqn]
trunk_layers = [32, 16]
loss = "huber"
communication = false
)");
  const Config c = LoadConfig(path, {});
  EXPECT_EQ(c.channel.bandwidth_hz, 10e6);
  EXPECT_EQ(c.channel.pathloss_exponent, 3.0);
  EXPECT_EQ(c.flight.steps, 100);
  EXPECT_EQ(c.ddqn.trunk_layers, (std::vector<int>{32, 16}));
  EXPECT_EQ(c.ddqn.loss, LossKind::kHuber);
  EXPECT_EQ(c.ddqn.communication, Communication::kNone);  // the old bool, as an alias
  EXPECT_EQ(c.channel.noise_power_w, 8e-13);              // untouched keys keep their defaults
  EXPECT_EQ(c.flight.radius_min_m, 50.0);
}

TEST(ConfigTest, SetOverridesWinOverTheFileAndApplyInOrder) {
  const std::string path =
      WriteFile("precedence.toml", "[flight]\nsteps = 100\ntimestep_s = 1.0\n");
  const Config c = LoadConfig(path, {"flight.steps=50", "channel.bandwidth_hz=1e-3",
                                     "flight.steps = 60", "ddqn.value_layers=[8,8]"});
  EXPECT_EQ(c.flight.steps, 60);
  EXPECT_EQ(c.flight.timestep_s, 1.0);  // from the file
  EXPECT_EQ(c.channel.bandwidth_hz, 1e-3);
  EXPECT_EQ(c.ddqn.value_layers, (std::vector<int>{8, 8}));
}

TEST(ConfigTest, CrossKeyRulesApplyToTheFinalConfigOnly) {
  // r_min = 2000 > r_max = 1000 alone would be invalid; the later override fixes it.
  const Config c =
      LoadConfig(std::nullopt, {"flight.radius_min_m=2000", "flight.radius_max_m=3000"});
  EXPECT_EQ(c.flight.radius_min_m, 2000.0);
  EXPECT_EQ(c.flight.radius_max_m, 3000.0);
}

TEST(ConfigTest, SetAndGetSingleKeys) {
  Config c;
  SetConfigValue(c, "hover.rotors", "8");
  SetConfigValue(c, "ddqn.trunk_layers", "16,16");
  EXPECT_EQ(c.hover.rotors, 8);
  EXPECT_EQ(GetConfigValue(c, "ddqn.trunk_layers"), "[16, 16]");
  EXPECT_EQ(GetConfigValue(c, "channel.bandwidth_hz"), "2e7");
  EXPECT_EQ(GetConfigValue(c, "ddqn.loss"), "mse");
  EXPECT_EQ(ErrorOf([&] { GetConfigValue(c, "hover.rotor"); }),
            "config: unknown key 'hover.rotor' (did you mean 'hover.rotors'?)");
}

// ---------------------------------------------------------------------------------------
// Errors: every message is one line naming the key and the value.

TEST(ConfigErrorTest, UnknownKeysAndSections) {
  EXPECT_EQ(SetError({"channel.bandwith_hz=1"}),
            "config: unknown key 'channel.bandwith_hz' (did you mean 'channel.bandwidth_hz'?)");
  EXPECT_EQ(SetError({"chanel.bandwidth_hz=1"}),
            "config: unknown key 'chanel.bandwidth_hz' (did you mean 'channel.bandwidth_hz'?)");
  EXPECT_EQ(SetError({"weather.wind_mps=1"}), "config: unknown key 'weather.wind_mps'");
  EXPECT_EQ(SetError({"flight.steps"}), "config: --set 'flight.steps': expected key=value");
  EXPECT_EQ(SetError({"=5"}), "config: --set '=5': expected key=value");

  EXPECT_THAT(TomlError("unknown_key.toml", "[channel]\nbandwith_hz = 1e6\n"),
              AllOf(StartsWith("config: "), HasSubstr("unknown_key.toml:2:1: "),
                    HasSubstr("unknown key 'channel.bandwith_hz'"),
                    HasSubstr("did you mean 'channel.bandwidth_hz'")));
  EXPECT_THAT(TomlError("unknown_section.toml", "[chanel]\nbandwidth_hz = 1e6\n"),
              AllOf(HasSubstr("unknown_section.toml:1:"), HasSubstr("unknown section 'chanel'"),
                    HasSubstr("did you mean 'channel'")));
  EXPECT_THAT(TomlError("top_level.toml", "steps = 5\n"), HasSubstr("unknown section 'steps'"));
  EXPECT_THAT(TomlError("not_table.toml", "flight = 5\n"),
              AllOf(HasSubstr("'flight' must be a table"), HasSubstr("5")));
  EXPECT_THAT(TomlError("subtable.toml", "[flight.extra]\nx = 1\n"),
              HasSubstr("unknown key 'flight.extra'"));
}

TEST(ConfigErrorTest, SweepKeysAreAnsweredLikeEveryOtherSection) {
  // A typo in the [sweep] table, in a file or --set, names the closest key.
  EXPECT_EQ(TomlError("sweep_typo.toml", "[sweep]\ntrain_episode = 3\n"),
            "config: " + ::testing::TempDir() +
                "fwuav_config_test_sweep_typo.toml:2:1: unknown key 'sweep.train_episode' (did "
                "you mean 'sweep.train_episodes'?)");
  EXPECT_EQ(SetError({"sweep.eval_episode=3"}),
            "config: unknown key 'sweep.eval_episode' (did you mean 'sweep.eval_episodes'?)");
  // The episode length is flight.steps.
  EXPECT_EQ(SetError({"sweep.steps=3"}),
            "config: unknown key 'sweep.steps' (did you mean 'flight.steps'?)");
  // Fleet specs: the sweep's own messages, naming the key.
  EXPECT_EQ(SetError({"sweep.uavs=4:2"}), "config: sweep.uavs = '4:2': STOP 2 is below START 4");
  EXPECT_EQ(SetError({"sweep.uavs=2,2"}), "config: sweep.uavs = '2,2': fleet size 2 is repeated");
  EXPECT_EQ(SetError({"sweep.uavs=0:4"}), "config: sweep.uavs = '0:4': START 0 must be >= 1");
  EXPECT_EQ(SetError({"sweep.uavs=[]"}),
            "config: sweep.uavs = '[]': expected START:STOP[:STEP] or a list like 2,4,6 (fleet "
            "size '' is not a whole number)");
  EXPECT_EQ(SetError({"sweep.uavs=2:x"}),
            "config: sweep.uavs = '2:x': expected START:STOP[:STEP] or a list like 2,4,6 (STOP "
            "'x' is not a whole number)");
  EXPECT_EQ(SetError({"sweep.uavs=10001"}),
            "config: sweep.uavs = '10001': fleet size 10001 is outside [1, 10000]");
  EXPECT_EQ(SetError({"sweep.train_episodes=0"}),
            "config: sweep.train_episodes = 0: must be in [1, 100000000]");
  EXPECT_EQ(SetError({"sweep.seeds=1001"}), "config: sweep.seeds = 1001: must be in [1, 1000]");
  EXPECT_EQ(SetError({"sweep.seed=-1"}),
            "config: sweep.seed = '-1': expected an integer in [0, 18446744073709551615]");
  EXPECT_EQ(SetError({"sweep.learners=ddqn,,improved"}),
            "config: sweep.learners = 'ddqn,,improved': expected a comma list of names like "
            "ddqn,improved");
  EXPECT_THAT(TomlError("sweep_learners.toml", "[sweep]\nlearners = []\n"),
              HasSubstr("sweep.learners = '': must be a non-empty list of names without commas"));
  EXPECT_THAT(TomlError("sweep_learners2.toml", "[sweep]\nlearners = [\"a,b\"]\n"),
              HasSubstr("sweep.learners = 'a,b': must be a non-empty list"));
  EXPECT_THAT(TomlError("sweep_table.toml", "sweep = 3\n"),
              HasSubstr("'sweep' must be a table ([sweep]), not 3"));
}

TEST(ConfigTest, SweepKeysReadAsTheSweepHasAlwaysReadThem) {
  const Config c = LoadConfig(WriteFile("sweep.toml",
                                        "[sweep]\nuavs = \"2:6:2\"\nseed = 9223372036854775807\n"
                                        "learners = [\"ddqn\", \"improved\"]\n"),
                              {"sweep.train_episodes=3"});
  EXPECT_EQ(c.sweep.uavs, (std::vector<int>{2, 4, 6}));
  EXPECT_EQ(c.sweep.seed, 9223372036854775807u);
  EXPECT_EQ(c.sweep.train_episodes, 3);
  EXPECT_EQ(c.sweep.learners, (std::vector<std::string>{"ddqn", "improved"}));
  EXPECT_EQ(c.sweep.eval_episodes, 400);  // model.md §8
  EXPECT_EQ(LoadConfig(std::nullopt, {"sweep.uavs=[6, 2]"}).sweep.uavs, (std::vector<int>{2, 6}));
  EXPECT_EQ(GetConfigValue(c, "sweep.uavs"), "[2, 4, 6]");
  EXPECT_EQ(GetConfigValue(c, "sweep.learners"), "ddqn,improved");
  // A single run's loaders skip the table (foreign_tables), errors and all.
  const std::string bad = WriteFile("sweep_bad.toml", "[sweep]\nuavz = 1\n[flight]\nsteps = 9\n");
  EXPECT_EQ(LoadConfig(bad, {}, {"sweep"}).flight.steps, 9);
  EXPECT_EQ(LoadConfig(bad, {}, {"sweep"}).sweep.uavs, SweepParams{}.uavs);
}

TEST(ConfigErrorTest, ValuesThatDoNotParse) {
  EXPECT_EQ(SetError({"channel.pathloss_exponent=abc"}),
            "config: channel.pathloss_exponent = 'abc': expected a number");
  EXPECT_EQ(SetError({"flight.steps=2.5"}), "config: flight.steps = '2.5': expected an integer");
  EXPECT_EQ(SetError({"channel.bandwidth_hz=nan"}),
            "config: channel.bandwidth_hz = 'nan': expected a finite number");
  EXPECT_EQ(SetError({"channel.tx_power_w=inf"}),
            "config: channel.tx_power_w = 'inf': expected a finite number");
  EXPECT_EQ(SetError({"ddqn.communication=yes"}),
            "config: ddqn.communication = 'yes': must be one of chosen, none, previous");
  EXPECT_THAT(SetError({"ddqn.trunk_layers=64,x"}),
              StartsWith("config: ddqn.trunk_layers = '64,x': expected a list of integers"));
  EXPECT_EQ(SetError({"flight.steps="}), "config: flight.steps = '': expected an integer");
}

TEST(ConfigTest, RewardParsesAndDefaultsToTheLocalChange) {
  EXPECT_EQ(Config{}.ddqn.reward, Reward::kLocalChange);
  EXPECT_EQ(GetConfigValue(Config{}, "ddqn.reward"), "local-change");
  const Config c = ApplyOverrides({}, {"ddqn.reward=difference"});
  EXPECT_EQ(c.ddqn.reward, Reward::kDifference);
  EXPECT_EQ(ConfigToJson(c)["ddqn"]["reward"], "difference");
  EXPECT_EQ(ApplyOverrides({}, {"ddqn.reward=team"}).ddqn.reward, Reward::kTeam);
  EXPECT_EQ(GetConfigValue(ApplyOverrides({}, {"ddqn.reward=team"}), "ddqn.reward"), "team");
  EXPECT_EQ(SetError({"ddqn.reward=global"}),
            "config: ddqn.reward = 'global': must be one of local-change, difference, team");
}

TEST(ConfigTest, CommunicationAcceptsTheOldBoolsAsAliases) {
  EXPECT_EQ(ApplyOverrides({}, {"ddqn.communication=true"}).ddqn.communication,
            Communication::kChosen);
  EXPECT_EQ(ApplyOverrides({}, {"ddqn.communication=false"}).ddqn.communication,
            Communication::kNone);
  EXPECT_EQ(ApplyOverrides({}, {"ddqn.communication=previous"}).ddqn.communication,
            Communication::kPrevious);
  // An old checkpoint's config.json holds a JSON bool; it is written back by name.
  nlohmann::json j = ConfigToJson(Config{});
  j["ddqn"]["communication"] = false;
  const Config c = ConfigFromJson(j);
  EXPECT_EQ(c.ddqn.communication, Communication::kNone);
  EXPECT_EQ(ConfigToJson(c)["ddqn"]["communication"], "none");
  EXPECT_EQ(GetConfigValue(Config{}, "ddqn.communication"), "chosen");
}

TEST(ConfigTest, LearnerNamesStartWithDdqnAndAreDashSeparatedWords) {
  for (const char* good : {"ddqn", "ddqn-improved", "ddqn-n3-polyak", "ddqn-2"}) {
    EXPECT_EQ(LoadConfig(std::nullopt, {std::string("ddqn.name=") + good}).ddqn.name, good);
  }
  for (const char* bad : {"", "dqn", "ddqnx", "ddqn-", "ddqn--a", "ddqn-A", "ddqn_a", "min-radius",
                          "ddqn-a b", "ddqn-012345678901234567890123456789012345"}) {
    try {
      LoadConfig(std::nullopt, {std::string("ddqn.name=") + bad});
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("ddqn.name")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("ddqn or ddqn-WORD")) << e.what();
    }
  }
}

TEST(ConfigTest, OverlayTableSetsOnlyThatTable) {
  const Config base = LoadConfig(std::nullopt, {"ddqn.batch_size=64", "flight.steps=30"});
  const Config c = OverlayTable(base,
                                "[sweep]\nuavs = [2]\n[ddqn]\nname = \"ddqn-b\"\n"
                                "learning_rate = 1e-3\n",
                                "b.toml", "ddqn", {"sweep"});
  EXPECT_EQ(c.ddqn.name, "ddqn-b");
  EXPECT_EQ(c.ddqn.learning_rate, 1e-3);
  EXPECT_EQ(c.ddqn.batch_size, 64);  // the base's, kept
  EXPECT_EQ(c.flight.steps, 30);
  try {
    OverlayTable(base, "[ddqn]\nname = \"ddqn-b\"\n[trial]\nneighbours = 3\n", "b.toml", "ddqn");
    ADD_FAILURE() << "accepted [trial]";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("b.toml:3:2: [trial]: only [ddqn] may be set here"))
        << e.what();
  }
  EXPECT_THROW(OverlayTable(base, "[ddqn]\nbatch_size = 0\n", "b.toml", "ddqn"), ConfigError);
}

TEST(ConfigTest, ActionEncodingParsesBothNamesAndRejectsOthers) {
  EXPECT_EQ(Config{}.ddqn.action_encoding, ActionEncoding::kScalar);
  EXPECT_EQ(GetConfigValue(Config{}, "ddqn.action_encoding"), "scalar");
  EXPECT_EQ(ApplyOverrides({}, {"ddqn.action_encoding=scalar"}).ddqn.action_encoding,
            ActionEncoding::kScalar);
  const Config one_hot = ApplyOverrides({}, {"ddqn.action_encoding=one-hot"});
  EXPECT_EQ(one_hot.ddqn.action_encoding, ActionEncoding::kOneHot);
  EXPECT_EQ(ConfigToJson(one_hot)["ddqn"]["action_encoding"], "one-hot");
  EXPECT_EQ(SetError({"ddqn.action_encoding=onehot"}),
            "config: ddqn.action_encoding = 'onehot': must be one of scalar, one-hot (did you "
            "mean 'one-hot'?)");
}

TEST(ConfigErrorTest, TomlValuesOfTheWrongType) {
  EXPECT_THAT(TomlError("int_as_float.toml", "[flight]\nsteps = 2.5\n"),
              AllOf(HasSubstr("int_as_float.toml:2:"),
                    HasSubstr("flight.steps = 2.5: expected an integer")));
  EXPECT_THAT(TomlError("string_as_number.toml", "[channel]\nbandwidth_hz = \"abc\"\n"),
              HasSubstr("channel.bandwidth_hz = 'abc': expected a number"));
  EXPECT_THAT(TomlError("nan.toml", "[channel]\nbandwidth_hz = nan\n"),
              HasSubstr("channel.bandwidth_hz = nan: expected a finite number"));
  EXPECT_THAT(TomlError("bool.toml", "[ddqn]\ncommunication = 1\n"),
              HasSubstr("ddqn.communication = 1: expected a string"));
  EXPECT_THAT(TomlError("list.toml", "[ddqn]\ntrunk_layers = [64, \"a\"]\n"),
              AllOf(HasSubstr("ddqn.trunk_layers = [ 64, 'a' ]"),
                    HasSubstr("expected an array of integers")));
  EXPECT_THAT(TomlError("string.toml", "[ddqn]\nloss = 3\n"),
              HasSubstr("ddqn.loss = 3: expected a string"));
  EXPECT_THAT(TomlError("big.toml", "[flight]\nsteps = 99999999999\n"),
              HasSubstr("flight.steps = 99999999999: integer out of range"));
}

TEST(ConfigErrorTest, MalformedAndUnreadableFiles) {
  const std::string parse = TomlError("malformed.toml", "[flight]\nsteps = = 3\n");
  EXPECT_THAT(parse, AllOf(StartsWith("config: "), HasSubstr("malformed.toml:2:")));
  EXPECT_EQ(parse.find('\n'), std::string::npos);

  const std::string missing = ::testing::TempDir() + "fwuav_config_test_does_not_exist.toml";
  EXPECT_THAT(ErrorOf([&] { LoadConfig(missing, {}); }),
              AllOf(HasSubstr("cannot read config file"), HasSubstr(missing)));
  EXPECT_THAT(ErrorOf([&] { LoadConfig(::testing::TempDir(), {}); }), HasSubstr("is a directory"));
}

struct RuleCase {
  std::vector<std::string> overrides;
  std::vector<std::string> expected;  // substrings of the message
};

void PrintTo(const RuleCase& rule_case, std::ostream* os) {
  for (const std::string& o : rule_case.overrides) *os << "--set " << o << " ";
}

class ConfigRuleTest : public ::testing::TestWithParam<RuleCase> {};

TEST_P(ConfigRuleTest, ViolationNamesTheKeysAndValues) {
  const std::string message = SetError(GetParam().overrides);
  ASSERT_THAT(message, StartsWith("config: "));
  EXPECT_EQ(message.find('\n'), std::string::npos);
  for (const std::string& part : GetParam().expected) EXPECT_THAT(message, HasSubstr(part));
}

INSTANTIATE_TEST_SUITE_P(
    Rules, ConfigRuleTest,
    ::testing::Values(
        RuleCase{{"flight.radius_min_m=1000"},
                 {"flight.radius_min_m = 1000.0 must be < flight.radius_max_m = 1000.0"}},
        RuleCase{{"flight.radius_min_m=0"}, {"flight.radius_min_m = 0.0: must be > 0"}},
        RuleCase{{"flight.height_min_m=300"},
                 {"flight.height_min_m = 300.0 must be < flight.height_max_m = 300.0"}},
        RuleCase{{"flight.initial_height_m=400"},
                 {"flight.initial_height_m = 400.0 must be in [flight.height_min_m = 20.0, "
                  "flight.height_max_m = 300.0]"}},
        RuleCase{{"flight.initial_height_m=10"}, {"flight.initial_height_m = 10.0"}},
        RuleCase{{"flight.steps=0"}, {"flight.steps = 0: must be in [1, 10000000]"}},
        RuleCase{{"flight.steps=10000001"}, {"flight.steps = 10000001: must be in [1, 10000000]"}},
        RuleCase{{"flight.timestep_s=-2"}, {"flight.timestep_s = -2.0: must be > 0"}},
        RuleCase{{"flight.radius_step_m=0"}, {"flight.radius_step_m = 0.0"}},
        RuleCase{{"trial.user_density_per_km2=0"}, {"trial.user_density_per_km2 = 0.0"}},
        RuleCase{{"trial.neighbours=-1"}, {"trial.neighbours = -1: must be in [0, 64]"}},
        RuleCase{{"trial.users=uniform"}, {"trial.users = 'uniform': must be one of ppp, thomas"}},
        RuleCase{{"trial.cluster_sigma_m=50"},
                 {"trial.cluster_sigma_m = 50.0 applies only to trial.users = 'thomas', not "
                  "trial.users = 'ppp'"}},
        RuleCase{{"trial.cluster_density_per_km2=1"},
                 {"trial.cluster_density_per_km2 = 1.0 applies only to trial.users = 'thomas'"}},
        RuleCase{{"trial.users=thomas", "trial.cluster_sigma_m=0"},
                 {"trial.cluster_sigma_m = 0.0: must be in (0, 10000]"}},
        RuleCase{{"trial.users=thomas", "trial.cluster_sigma_m=20000"},
                 {"trial.cluster_sigma_m = 20000.0: must be in (0, 10000]"}},
        RuleCase{{"trial.users=thomas", "trial.cluster_density_per_km2=-1"},
                 {"trial.cluster_density_per_km2 = -1.0: must be in (0, 10000]"}},
        RuleCase{{"trial.users=thomas", "trial.cluster_density_per_km2=1e-5"},
                 {"trial.user_density_per_km2 = 10.0 must be <= 1e5 x "
                  "trial.cluster_density_per_km2 = 1e-5 (at most 1e5 expected users per hotspot)"}},
        RuleCase{{"trial.user_density_per_km2=1e-9"},
                 {"trial.user_density_per_km2 = 1e-9 must be >= trial.uav_density_per_km2 = 0.2",
                  "needs at least U"}},
        RuleCase{{"trial.user_density_per_km2=1e9"},
                 {"trial.user_density_per_km2 = 1e9", "trial.uav_density_per_km2 = 0.2"}},
        RuleCase{{"channel.bandwidth_hz=0"}, {"channel.bandwidth_hz = 0.0: must be > 0"}},
        RuleCase{{"channel.noise_power_w=-1e-13"}, {"channel.noise_power_w = -1e-13"}},
        RuleCase{{"channel.pathloss_exponent=0"}, {"channel.pathloss_exponent = 0.0"}},
        RuleCase{{"channel.beamwidth_deg=180"},
                 {"channel.beamwidth_deg = 180.0: must be in (0, 180)"}},
        // The channel model's keys (model.md §11): ranges, names, what applies to which model.
        RuleCase{{"channel.model=al-hourani", "channel.carrier_ghz=0.4"},
                 {"channel.carrier_ghz = 0.4: must be in [0.5, 100]"}},
        RuleCase{{"channel.model=3gpp-uma-av", "channel.carrier_ghz=101"},
                 {"channel.carrier_ghz = 101.0: must be in [0.5, 100]"}},
        RuleCase{{"channel.model=alhourani"},
                 {"channel.model = 'alhourani': must be one of paper, al-hourani, 3gpp-uma-av, "
                  "3gpp-umi-av (did you mean 'al-hourani'?)"}},
        RuleCase{{"channel.model=3gpp-uma-a"},
                 {"channel.model = '3gpp-uma-a': must be one of", "(did you mean '3gpp-uma-av'?)"}},
        RuleCase{{"channel.model=free-space"},
                 {"channel.model = 'free-space': must be one of paper, al-hourani, 3gpp-uma-av, "
                  "3gpp-umi-av"}},
        RuleCase{{"channel.environment=dense_urban"},
                 {"channel.environment = 'dense_urban': must be one of suburban, urban, "
                  "dense-urban, highrise-urban (did you mean 'dense-urban'?)"}},
        RuleCase{{"channel.antenna=isotropc"},
                 {"channel.antenna = 'isotropc': must be one of cone, isotropic (did you mean "
                  "'isotropic'?)"}},
        RuleCase{{"channel.los=dbmean"},
                 {"channel.los = 'dbmean': must be one of db-mean, power-mean, sampled (did you "
                  "mean 'db-mean'?)"}},
        RuleCase{{"channel.los=sampled"},
                 {"channel.los = 'sampled' applies only to channel.model = 'al-hourani', "
                  "'3gpp-uma-av' or '3gpp-umi-av', not channel.model = 'paper'"}},
        RuleCase{{"channel.model=3gpp-uma-av", "channel.decorrelation_m=20"},
                 {"channel.decorrelation_m = 20.0 applies only to channel.los = 'sampled', not "
                  "channel.los = 'db-mean'"}},
        RuleCase{
            {"channel.model=3gpp-uma-av", "channel.los=sampled", "channel.decorrelation_m=0.5"},
            {"channel.decorrelation_m = 0.5"}},
        RuleCase{{"channel.environment=suburban"},
                 {"channel.environment = 'suburban' applies only to channel.model = "
                  "'al-hourani', not channel.model = 'paper'"}},
        RuleCase{{"channel.model=3gpp-umi-av", "channel.environment=highrise-urban"},
                 {"channel.environment = 'highrise-urban' applies only to channel.model = "
                  "'al-hourani', not channel.model = '3gpp-umi-av'"}},
        RuleCase{{"channel.carrier_ghz=3.5"},
                 {"channel.carrier_ghz = 3.5 applies only to channel.model = 'al-hourani', "
                  "'3gpp-uma-av' or '3gpp-umi-av', not channel.model = 'paper'"}},
        RuleCase{{"channel.los=power-mean"},
                 {"channel.los = 'power-mean' applies only to channel.model = 'al-hourani', "
                  "'3gpp-uma-av' or '3gpp-umi-av', not channel.model = 'paper'"}},
        RuleCase{{"channel.model=al-hourani", "channel.pathloss_exponent=2.5"},
                 {"channel.pathloss_exponent = 2.5 applies only to channel.model = 'paper', not "
                  "channel.model = 'al-hourani'"}},
        RuleCase{{"channel.model=3gpp-uma-av", "channel.near_field_loss_db=-40"},
                 {"channel.near_field_loss_db = -40.0 applies only to channel.model = 'paper', "
                  "not channel.model = '3gpp-uma-av'"}},
        RuleCase{{"channel.antenna=isotropic", "channel.beamwidth_deg=45"},
                 {"channel.beamwidth_deg = 45.0 applies only to channel.antenna = 'cone', not "
                  "channel.antenna = 'isotropic'"}},
        RuleCase{{"channel.antenna=isotropic", "channel.gain_slope_db=10"},
                 {"channel.gain_slope_db = 10.0 applies only to channel.antenna = 'cone'"}},
        RuleCase{{"channel.antenna=isotropic", "channel.gain_floor_db=25"},
                 {"channel.gain_floor_db = 25.0 applies only to channel.antenna = 'cone'"}},
        RuleCase{{"fixed_wing.c2=0"}, {"fixed_wing.c2 = 0.0: must be > 0"}},
        RuleCase{{"hover.rotors=0"}, {"hover.rotors = 0: must be in [1, 64]"}},
        RuleCase{{"hover.rotor_radius_m=-0.25"}, {"hover.rotor_radius_m = -0.25"}},
        RuleCase{{"ddqn.learning_rate=0"}, {"ddqn.learning_rate = 0.0: must be > 0"}},
        RuleCase{{"ddqn.discount=1.5"}, {"ddqn.discount = 1.5: must be in [0, 1]"}},
        RuleCase{{"ddqn.batch_size=0"}, {"ddqn.batch_size = 0: must be in [1, 16384]"}},
        RuleCase{{"ddqn.batch_size=6000"},
                 {"ddqn.replay_capacity = 5000 must be >= ddqn.batch_size = 6000"}},
        RuleCase{{"ddqn.warmup_transitions=6000"},
                 {"ddqn.warmup_transitions = 6000 must be <= ddqn.replay_capacity = 5000"}},
        RuleCase{{"ddqn.warmup_transitions=500"},
                 {"ddqn.warmup_transitions = 500 must be >= ddqn.batch_size = 1000"}},
        RuleCase{{"ddqn.replay_capacity=100000000"}, {"ddqn.replay_capacity = 100000000"}},
        RuleCase{{"ddqn.replay_capacity=5000000", "ddqn.state_stack=64"},
                 {"ddqn.replay_capacity = 5000000", "ddqn.state_stack = 64", "1e8"}},
        // The bound counts the encoder's features: 1e6 x 4 x 44 = 1.76e8 > 1e8 with one-hot
        // actions (the scalar encoding's 1e6 x 4 x 16 = 6.4e7 passes:
        // ReplayBoundCountsTheEncoding).
        RuleCase{
            {"ddqn.replay_capacity=1000000", "ddqn.state_stack=4", "ddqn.action_encoding=one-hot"},
            {"ddqn.replay_capacity = 1000000 x ddqn.state_stack = 4 x 44 state features "
             "(ddqn.action_encoding = 'one-hot') must be <= 1e8"}},
        RuleCase{{"ddqn.target_period=0"}, {"ddqn.target_period = 0"}},
        RuleCase{{"ddqn.epsilon_start=0.0005"},
                 {"ddqn.epsilon_min = 0.001 must be <= ddqn.epsilon_start = 5e-4"}},
        RuleCase{{"ddqn.epsilon_min=1.5"}, {"ddqn.epsilon_min = 1.5: must be in [0, 1]"}},
        RuleCase{{"ddqn.epsilon_decay=0"}, {"ddqn.epsilon_decay = 0.0: must be in (0, 1]"}},
        RuleCase{{"ddqn.epsilon_decay=1.01"}, {"ddqn.epsilon_decay = 1.01"}},
        RuleCase{{"ddqn.state_stack=0"}, {"ddqn.state_stack = 0"}},
        RuleCase{{"ddqn.trunk_layers=[]"},
                 {"ddqn.trunk_layers = []: must be 1 to 8 sizes, each in [1, 1024]"}},
        RuleCase{{"ddqn.value_layers=64,0"}, {"ddqn.value_layers = [64, 0]"}},
        RuleCase{{"ddqn.advantage_layers=5000"}, {"ddqn.advantage_layers = [5000]"}},
        RuleCase{{"ddqn.loss=l1"}, {"ddqn.loss = 'l1': must be one of mse, huber"}},
        RuleCase{{"ddqn.decision_order=sorted"},
                 {"ddqn.decision_order = 'sorted': must be one of random, fixed"}},
        RuleCase{{"ddqn.adam_beta2=1"}, {"ddqn.adam_beta2 = 1.0: must be in [0, 1)"}},
        RuleCase{{"ddqn.n_step=0"}, {"ddqn.n_step = 0: must be in [1, 10000000]"}},
        RuleCase{{"flight.steps=4", "ddqn.n_step=4"},
                 {"ddqn.n_step = 4 must be <= the decisions per episode, 3 (flight.steps = 4, "
                  "ddqn.action_repeat = 1)"}},
        RuleCase{{"ddqn.action_repeat=0"}, {"ddqn.action_repeat = 0: must be in [1, 10000000]"}},
        RuleCase{{"ddqn.target_tau=1.5"}, {"ddqn.target_tau = 1.5: must be in [0, 1]"}},
        RuleCase{{"ddqn.target_tau=-0.1"}, {"ddqn.target_tau = -0.1: must be in [0, 1]"}},
        RuleCase{{"ddqn.shared_updates=all"},
                 {"ddqn.shared_updates = 'all': must be one of one, per-agent"}},
        RuleCase{{"ddqn.shared_updates=per-agent"},
                 {"ddqn.shared_updates = 'per-agent' needs ddqn.shared_parameters = true, not "
                  "ddqn.shared_parameters = false"}}));

TEST(ConfigErrorTest, ValidateConfigRejectsNonFiniteValuesSetInCode) {
  Config c;
  c.channel.near_field_loss_db = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ErrorOf([&] { ValidateConfig(c); }),
            "config: channel.near_field_loss_db = nan: must be a finite number");
}

TEST(ConfigTest, ReplayBoundCountsTheEncoding) {
  // 1e6 x 4 x 16 = 6.4e7 <= 1e8: the scalar encoding passes where one-hot (x 44) fails above.
  EXPECT_NO_THROW(ApplyOverrides(Config{}, {"ddqn.replay_capacity=1000000", "ddqn.state_stack=4"}));
  // The cap's edge: 1e8 / (4 x 16) = 1562500 values pass, one more transition fails.
  EXPECT_NO_THROW(ApplyOverrides(Config{}, {"ddqn.replay_capacity=1562500", "ddqn.state_stack=4"}));
  EXPECT_THAT(SetError({"ddqn.replay_capacity=1562501", "ddqn.state_stack=4"}), HasSubstr("1e8"));
}

// ---------------------------------------------------------------------------------------
// JSON and TOML forms.

TEST(ConfigJsonTest, EveryKeyIsChangedByTheTestFixture) {
  std::set<std::string> changed;
  for (const std::string& o : EveryKeyChanged()) changed.insert(o.substr(0, o.find('=')));
  const std::vector<std::string> keys = ConfigKeys();
  std::set<std::string> model_keys;
  for (const std::string& o : EveryChannelModelKeyChanged()) {
    model_keys.insert(o.substr(0, o.find('=')));
  }
  std::set<std::string> all = changed;
  all.insert(model_keys.begin(), model_keys.end());
  EXPECT_EQ(all, std::set<std::string>(keys.begin(), keys.end()));
  const Config c = LoadConfig(std::nullopt, EveryKeyChanged());
  const Config m = LoadConfig(std::nullopt, EveryChannelModelKeyChanged());
  const Config defaults;
  for (const std::string& key : keys) {
    const Config& which = changed.count(key) != 0 ? c : m;
    EXPECT_NE(GetConfigValue(which, key), GetConfigValue(defaults, key)) << key;
  }
}

TEST(ConfigJsonTest, IsNestedBySection) {
  const nlohmann::json j = ConfigToJson(Config{});
  EXPECT_EQ(j.size(), 9u);
  EXPECT_EQ(j["oracle"]["refine"], "window");
  EXPECT_EQ(j["sweep"]["uavs"], nlohmann::json({2, 4, 6, 8, 10, 12, 14, 16, 18, 20}));
  EXPECT_EQ(j["sweep"]["learners"], nlohmann::json({"ddqn"}));
  EXPECT_EQ(j["sweep"]["seed"], 1);
  EXPECT_EQ(j["channel"]["bandwidth_hz"], 20e6);
  EXPECT_EQ(j["flight"]["steps"], 250);
  EXPECT_EQ(j["ddqn"]["trunk_layers"], nlohmann::json({64, 64, 64, 64}));
  EXPECT_EQ(j["ddqn"]["loss"], "mse");
  EXPECT_EQ(j["ddqn"]["communication"], "chosen");
  std::size_t count = 0;
  for (const auto& [section, members] : j.items()) count += members.size();
  EXPECT_EQ(count, ConfigKeys().size());
}

TEST(ConfigJsonTest, RoundTripsEveryKey) {
  const Config c = LoadConfig(std::nullopt, EveryKeyChanged());
  const Config back = ConfigFromJson(nlohmann::json::parse(ConfigToJson(c).dump()));
  ExpectSameConfig(c, back);
  EXPECT_EQ(back.channel.noise_power_w, 1.1e-13);
  EXPECT_EQ(back.ddqn.advantage_layers, (std::vector<int>{32, 8, 4}));
  EXPECT_EQ(back.ddqn.decision_order, DecisionOrder::kFixed);
  EXPECT_TRUE(back.ddqn.shared_parameters);
  EXPECT_EQ(back.sweep.uavs, (std::vector<int>{3, 6, 9}));
  EXPECT_EQ(back.sweep.seed, 18446744073709551615u);
  EXPECT_EQ(back.sweep.learners, (std::vector<std::string>{"ddqn", "improved", "my file.toml"}));
  ExpectSameConfig(Config{}, ConfigFromJson(ConfigToJson(Config{})));
  const Config m = LoadConfig(std::nullopt, EveryChannelModelKeyChanged());
  const Config m_back = ConfigFromJson(nlohmann::json::parse(ConfigToJson(m).dump()));
  ExpectSameConfig(m, m_back);
  EXPECT_EQ(ConfigToJson(m)["channel"]["model"], "al-hourani");
  EXPECT_EQ(m_back.channel.model, ChannelModel::kAlHourani);
  EXPECT_EQ(m_back.channel.environment, AlHouraniEnvironment::kDenseUrban);
  EXPECT_EQ(m_back.channel.antenna, AntennaPattern::kIsotropic);
  EXPECT_EQ(m_back.channel.carrier_ghz, 3.5);
  EXPECT_EQ(m_back.channel.los, LosMode::kSampled);
  // Fleet sizes also read as a spec, and any order; the same checks as TOML and --set.
  using nlohmann::json;
  EXPECT_EQ(ConfigFromJson(json{{"sweep", {{"uavs", "2:6:2"}}}}).sweep.uavs,
            (std::vector<int>{2, 4, 6}));
  EXPECT_EQ(ConfigFromJson(json{{"sweep", {{"uavs", {6, 2}}}}}).sweep.uavs,
            (std::vector<int>{2, 6}));
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"sweep", {{"uavs", {2, 2}}}}});
            }),
            "config: sweep.uavs = [2,2]: fleet size 2 is repeated");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"sweep", {{"seed", -3}}}});
            }),
            "config: sweep.seed = -3: expected a non-negative integer");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"sweep", {{"learners", {"ddqn", 3}}}}});
            }),
            "config: sweep.learners = [\"ddqn\",3]: expected an array of strings");
}

TEST(ConfigJsonTest, IsStrict) {
  using nlohmann::json;
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"channel", {{"bandwith_hz", 1.0}}}});
            }),
            "config: unknown key 'channel.bandwith_hz' (did you mean 'channel.bandwidth_hz'?)");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"seed", 3}}, "run/config.json");
            }),
            "config: run/config.json: unknown section 'seed' (did you mean 'sweep'?)");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"flight", {{"steps", 2.5}}}});
            }),
            "config: flight.steps = 2.5: expected an integer");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"channel", {{"bandwidth_hz", "abc"}}}});
            }),
            "config: channel.bandwidth_hz = \"abc\": expected a number");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"ddqn", {{"trunk_layers", {64, -1}}}}});
            }),
            "config: ddqn.trunk_layers = [64, -1]: must be 1 to 8 sizes, each in [1, 1024]");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"flight", 3}});
            }),
            "config: 'flight' must be an object, not 3");
  EXPECT_EQ(ErrorOf([] { ConfigFromJson(json::array()); }),
            "config: expected an object of sections, got []");
  EXPECT_EQ(ErrorOf([] {
              ConfigFromJson(json{{"flight", {{"radius_min_m", 2000}}}}, "x.json");
            }),
            "config: x.json: flight.radius_min_m = 2000.0 must be < flight.radius_max_m = 1000.0");
}

TEST(ConfigTomlTest, RoundTripsEveryKey) {
  const Config c = LoadConfig(std::nullopt, EveryKeyChanged());
  const std::string path = WriteFile("roundtrip.toml", ConfigToToml(c));
  ExpectSameConfig(c, LoadConfig(path, {}));

  const std::string defaults_path = WriteFile("defaults.toml", ConfigToToml(Config{}));
  ExpectSameConfig(Config{}, LoadConfig(defaults_path, {}));

  const Config m = LoadConfig(std::nullopt, EveryChannelModelKeyChanged());
  const std::string toml = ConfigToToml(m);
  EXPECT_THAT(toml, HasSubstr("\nmodel = \"al-hourani\"\n"));
  EXPECT_THAT(toml, HasSubstr("\nenvironment = \"dense-urban\"\n"));
  EXPECT_THAT(toml, HasSubstr("\ncarrier_ghz = 3.5\n"));
  EXPECT_THAT(toml, HasSubstr("\nlos = \"sampled\"\n"));
  ExpectSameConfig(m, LoadConfig(WriteFile("model_roundtrip.toml", toml), {}));
}

TEST(ConfigTomlTest, IsCommentedAndEditable) {
  const std::string toml = ConfigToToml(Config{});
  EXPECT_THAT(toml, HasSubstr("[channel]\n"));
  EXPECT_THAT(toml, HasSubstr("# B: per-user bandwidth [Hz]; > 0\nbandwidth_hz = 2e7\n"));
  EXPECT_THAT(toml, HasSubstr("trunk_layers = [64, 64, 64, 64]\n"));
  EXPECT_THAT(toml, HasSubstr("loss = \"mse\"\n"));
  EXPECT_THAT(toml, HasSubstr("steps = 250\n"));
  EXPECT_THAT(toml, HasSubstr("[sweep]\n"));
  EXPECT_THAT(toml, HasSubstr("uavs = [2, 4, 6, 8, 10, 12, 14, 16, 18, 20]\n"));
  EXPECT_THAT(toml, HasSubstr("learners = [\"ddqn\"]\n"));
  Config big;
  big.sweep.seed = 18446744073709551615u;
  EXPECT_THAT(ConfigToToml(big), HasSubstr("seed = \"18446744073709551615\"\n"));
}

TEST(ConfigReferenceTest, ListsEveryKeyWithTypeDefaultAndHelp) {
  const std::string reference = ConfigReference();
  for (const std::string& key : ConfigKeys()) EXPECT_THAT(reference, HasSubstr(key));
  EXPECT_THAT(reference, HasSubstr("[channel]"));
  EXPECT_THAT(reference,
              testing::ContainsRegex(
                  "channel.bandwidth_hz +number +2e7 +> 0 +B: per-user bandwidth \\[Hz\\]"));
  EXPECT_THAT(reference, testing::ContainsRegex("flight.steps +integer +250 "));
  EXPECT_THAT(reference, testing::ContainsRegex("ddqn.loss +string +mse +one of mse, huber"));
  // `fwuav config --list` has the sweep's rows, whose help names the option that overrides each.
  EXPECT_THAT(reference, HasSubstr("\n[sweep]  The fleet sweep (model.md §8), read by fwuav sweep "
                                   "only"));
  EXPECT_THAT(reference,
              testing::ContainsRegex("sweep.uavs +fleet sizes +\\[2, 4, 6, 8, 10, 12, 14, 16, 18, "
                                     "20\\] +distinct sizes in \\[1, 10000\\], ascending +fleet "
                                     "sizes U"));
  EXPECT_THAT(reference,
              testing::ContainsRegex("sweep.train_episodes +integer +500 +in \\[1, 100000000\\] "
                                     "+training episodes per fleet size and seed "
                                     "\\(--train-episodes\\)"));
  EXPECT_THAT(reference, testing::ContainsRegex("sweep.seed +uint64 +1 +in \\[0, 2\\^64 - 1\\]"));
  EXPECT_THAT(reference, testing::ContainsRegex("sweep.learners +string list +ddqn +a non-empty"));
}

}  // namespace
}  // namespace fwuav
