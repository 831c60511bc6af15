#include "analysis/physics_params.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "analysis/scene.h"

namespace vsg::analysis {
namespace {

// One row per parameter: the field reached through a pair of captureless lambdas (so the table
// is a constant array of plain function pointers). The reasons repeat, in short, the sources
// written beside the defaults in sim/plant.h and sim/trial.h.
#define VSG_FIELD(path) \
  [](const sim::TrialConfig& c) { return static_cast<double>(c.path); }, \
      [](sim::TrialConfig& c, double v) { c.path = v; }

constexpr std::array kParameters{
    PhysicsParameter{"contact.friction", "1", 0.0, 2.0,
                     "Coulomb coefficient of every contact pair not set by its own parameter "
                     "below (the single coefficient before the split; alone it sets them all, "
                     "as it did); 0 = the object's own",
                     VSG_FIELD(plant.contact.friction)},
    PhysicsParameter{"contact.finger_object_friction", "1", 0.0, 2.0,
                     "Coulomb coefficient of the fingertips, finger links and palm against the "
                     "object; 0 = contact.friction, else the object's own (plan object.friction, "
                     "else 0.5: the previous single coefficient, an estimate for fingertip "
                     "rubber on plastic, not a measurement; no source gives the DLR/HIT II "
                     "fingertip material)",
                     VSG_FIELD(plant.contact.finger_object_friction)},
    PhysicsParameter{"contact.object_table_friction", "1", 0.0, 2.0,
                     "Coulomb coefficient of the object against the table; 0 = contact.friction, "
                     "else the object's own (plan object.friction, else 0.5: the previous single "
                     "coefficient, not a measurement)",
                     VSG_FIELD(plant.contact.object_table_friction)},
    PhysicsParameter{"contact.hand_table_friction", "1", 0.0, 2.0,
                     "Coulomb coefficient of the fingertips, links and palm against the table; "
                     "0 = contact.friction, else the object's own (as before the split; 0.5 for "
                     "built-ins, not a measurement)",
                     VSG_FIELD(plant.contact.hand_table_friction)},
    PhysicsParameter{"contact.patch_torsion_scale", "1", 0.0, 1.0,
                     "factor on the fingertip patch's resistance to spin about the contact "
                     "normal (Hertz patch: stiffness 4/3 kappa E* a^3, limit 3 pi/16 mu a f_n, "
                     "Johnson 1985); 1 = the patch the normal law assumes, 0 = point contacts "
                     "(a two-finger pinch turns freely about its line)",
                     VSG_FIELD(plant.contact.patch_torsion_scale)},
    PhysicsParameter{"contact.hand_modulus_Pa", "Pa", 1e5, 1e10,
                     "Hertz modulus of the fingertip pads and links; 2e7 Pa, in series with the object's "
                     "about 7e6 Pa (a modelling choice, not measured on the hand)",
                     VSG_FIELD(plant.contact.hand_modulus_Pa)},
    PhysicsParameter{"contact.object_modulus_Pa", "Pa", 1e5, 1e10,
                     "Hertz modulus of the object surface, 2e7 Pa (a modelling choice, not measured)",
                     VSG_FIELD(plant.contact.object_modulus_Pa)},
    PhysicsParameter{"contact.dissipation_s_per_m", "s/m", 0.0, 100.0,
                     "Hunt-Crossley dissipation of every contact, 2 s/m (a modelling choice)",
                     VSG_FIELD(plant.contact.dissipation_s_per_m)},
    PhysicsParameter{"actuator.rotor_inertia_kg_m2", "kg m^2", 1e-7, 1e-1,
                     "reflected rotor inertia, an estimate: 0.4 g cm^2 rotor through a 100:1 "
                     "harmonic drive (no DLR/HIT II data sheet gives it)",
                     VSG_FIELD(plant.actuator.rotor_inertia_kg_m2)},
    PhysicsParameter{"actuator.viscous_friction_N_m_s_per_rad", "N m s/rad", 0.0, 10.0,
                     "drive viscous friction at the output, 0.01 N m s/rad (an estimate, no data sheet)",
                     VSG_FIELD(plant.actuator.viscous_friction_N_m_s_per_rad)},
    PhysicsParameter{"actuator.coulomb_friction_N_m", "N m", 0.0, 10.0,
                     "drive Coulomb friction, about 5 % of the 0.6 N m joint limit, typical of a "
                     "small harmonic drive",
                     VSG_FIELD(plant.actuator.coulomb_friction_N_m)},
    PhysicsParameter{"actuator.torque_noise_N_m", "N m", 0.0, 1.0,
                     "sigma of the joint torque sensor noise; the paper: below 0.01 N m",
                     VSG_FIELD(plant.actuator.torque_noise_N_m)},
    PhysicsParameter{"actuator.observer_bandwidth_rad_per_s", "rad/s", 1.0, 1e4,
                     "bandwidth of the external-torque observer of hands without joint torque "
                     "sensors (Allegro)",
                     VSG_FIELD(plant.actuator.observer_bandwidth_rad_per_s)},
    PhysicsParameter{"trial.friction_spread", "1", 0.0, 0.99,
                     "seeded friction scale, uniform in [1 - s, 1 + s], 0.1 (trial-to-trial "
                     "variation, a modelling choice)",
                     VSG_FIELD(friction_spread)},
    PhysicsParameter{"trial.mass_spread", "1", 0.0, 0.99,
                     "seeded object mass and inertia scale, uniform in [1 - s, 1 + s], 0.1 (a "
                     "modelling choice)",
                     VSG_FIELD(mass_spread)},
    PhysicsParameter{"trial.sensor_noise_spread", "1", 0.0, 0.99,
                     "seeded torque-noise sigma scale, uniform in [1 - s, 1 + s], 0.2 (a modelling "
                     "choice)",
                     VSG_FIELD(sensor_noise_spread)},
    PhysicsParameter{"trial.pose_noise_m", "m", 0.0, 0.05,
                     "sigma of the seeded object position noise on top of the grid error, 1 mm "
                     "(truncated at 3 sigma)",
                     VSG_FIELD(pose_noise_m)},
    PhysicsParameter{"trial.yaw_noise_rad", "rad", 0.0, 1.0,
                     "sigma of the seeded object yaw noise, 0.01 rad (truncated at 3 sigma)", VSG_FIELD(yaw_noise_rad)},
    PhysicsParameter{"trial.grasp_timeout_s", "s", 0.1, 60.0,
                     "time the executor gets to complete the grasp before the arm lifts anyway (or "
                     "no_grasp), 3 s",
                     VSG_FIELD(grasp_timeout_s)},
    PhysicsParameter{"trial.slip_tolerance_m", "m", 1e-4, 0.05,
                     "success: the object rose at least lift - this at the end of the hold, "
                     "10 mm (a definition without a source; held YCB grasps settle 0.4-20 mm in "
                     "the fingers; < trial.drop_lag_m)",
                     VSG_FIELD(slip_tolerance_m)},
    PhysicsParameter{"trial.drop_lag_m", "m", 1e-4, 0.05,
                     "dropped, the trial stops: the object lags the hand by more than this in the "
                     "lift or hold, 25 mm (half the 50 mm lift)",
                     VSG_FIELD(drop_lag_m)},
};

#undef VSG_FIELD

std::string Known() {
  std::string names;
  for (const PhysicsParameter& p : kParameters) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return names;
}

}  // namespace

std::span<const PhysicsParameter> PhysicsParameters() { return kParameters; }

const PhysicsParameter& FindPhysicsParameter(std::string_view name, std::string_view source) {
  for (const PhysicsParameter& p : kParameters) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument(std::string(source) + ": unknown physics parameter '" +
                              std::string(name) + "' (known: " + Known() + ")");
}

void SetPhysicsParameter(sim::TrialConfig& config, std::string_view name, double value,
                         std::string_view source) {
  const PhysicsParameter& p = FindPhysicsParameter(name, source);
  const std::string what = std::string(source) + ": " + std::string(name) + " = ";
  if (!std::isfinite(value)) throw std::invalid_argument(what + "a non-finite number");
  if (value < p.min || value > p.max) {
    throw std::invalid_argument(what + JsonNumber(value) + " " + std::string(p.unit) +
                                " is outside [" + JsonNumber(p.min) + ", " + JsonNumber(p.max) +
                                "]");
  }
  sim::TrialConfig changed = config;
  p.set(changed, value);
  try {
    changed.plant.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + JsonNumber(value) + ": " + e.what());
  }
  config = changed;
}

void ApplyPhysicsAssignment(sim::TrialConfig& config, std::string_view assignment) {
  const std::string source = "--set " + std::string(assignment);
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == assignment.size()) {
    throw std::invalid_argument(source + ": expected NAME=VALUE (e.g. "
                                "actuator.coulomb_friction_N_m=0.02)");
  }
  const std::string name(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE) {
    throw std::invalid_argument(source + ": '" + text + "' is not a number");
  }
  SetPhysicsParameter(config, name, value, "--set");
}

std::string PhysicsJson(const sim::TrialConfig& config) {
  std::string j = "{";
  for (const PhysicsParameter& p : kParameters) {
    j += (j.size() > 1 ? ", " : "") + JsonString(std::string(p.name)) + ": " +
         JsonNumber(p.get(config));
  }
  return j + "}";
}

sim::TrialConfig PhysicsFromJson(std::string_view json, std::string_view source) {
  sim::TrialConfig config;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string(source) + ": not JSON: " + e.what());
  }
  if (!j.is_object()) {
    throw std::invalid_argument(std::string(source) +
                                ": expected a JSON object {\"NAME\": number, ...}");
  }
  for (const auto& [name, value] : j.items()) {
    if (!value.is_number()) {
      throw std::invalid_argument(std::string(source) + ": " + name + ": expected a number, got " +
                                  value.dump());
    }
    SetPhysicsParameter(config, name, value.get<double>(), source);
  }
  return config;
}

bool SameStoredPhysics(std::string_view stored_json, const sim::TrialConfig& config) {
  if (stored_json.empty()) return PhysicsChanges(config).empty();
  try {
    return PhysicsJson(PhysicsFromJson(stored_json, "stored physics")) == PhysicsJson(config);
  } catch (const std::invalid_argument&) {
    return false;  // a name this version does not know: not the same physics
  }
}

std::string PhysicsChanges(const sim::TrialConfig& config) {
  const sim::TrialConfig defaults;
  std::string changes;
  for (const PhysicsParameter& p : kParameters) {
    const double v = p.get(config);
    if (v == p.get(defaults)) continue;
    changes += (changes.empty() ? "" : ", ") + std::string(p.name) + "=" + JsonNumber(v);
  }
  return changes;
}

}  // namespace vsg::analysis
