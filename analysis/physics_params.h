#pragma once
/// @file
/// The physical parameters of a simulated trial that a study may change, by name: one table
/// (name, SI unit, bounds, why the default is what it is) over sim::TrialConfig, so that
/// `vsgrasp simulate`, `coverage` and `benchmark` take the same `--physics FILE.json` and
/// `--set NAME=VALUE` (parsed in cli), a sweep stores the values it ran with, and a sensitivity study changes
/// one at a time. Plan parameters (detection threshold, springs, closing speed) are not here:
/// they belong to the plan, which both controllers share.

#include <span>
#include <string>
#include <string_view>

#include "sim/trial.h"

namespace vsg::analysis {

/// One settable parameter. `get`/`set` reach the field of sim::TrialConfig.
struct PhysicsParameter {
  std::string_view name;    ///< dotted, e.g. "actuator.rotor_inertia_kg_m2"
  std::string_view unit;    ///< SI unit, "1" for a pure number
  double min;               ///< smallest accepted value (inclusive)
  double max;               ///< largest accepted value (inclusive)
  std::string_view reason;  ///< where the default comes from (a source or a measurement)
  double (*get)(const sim::TrialConfig&);
  void (*set)(sim::TrialConfig&, double);
};

/// Every settable parameter, in a fixed order.
[[nodiscard]] std::span<const PhysicsParameter> PhysicsParameters();

/// The parameter named `name`. @throws std::invalid_argument "SOURCE: unknown physics
/// parameter 'NAME' (known: …)".
[[nodiscard]] const PhysicsParameter& FindPhysicsParameter(std::string_view name,
                                                           std::string_view source);

/// Sets one parameter after checking it is finite and within its bounds, then validates the
/// whole configuration. @throws std::invalid_argument "SOURCE: NAME = VALUE …: the rule".
void SetPhysicsParameter(sim::TrialConfig& config, std::string_view name, double value,
                         std::string_view source);

/// Applies "NAME=VALUE" (a `--set` flag). @throws std::invalid_argument naming the flag.
void ApplyPhysicsAssignment(sim::TrialConfig& config, std::string_view assignment);

/// Every parameter and its value as a JSON object in table order, numbers in their shortest
/// round-trip form: what a sweep ran with (stored with it, compared on resume).
[[nodiscard]] std::string PhysicsJson(const sim::TrialConfig& config);

/// A configuration from a JSON object {"NAME": number, …} (a `--physics` file or a stored
/// sweep's PhysicsJson): the defaults, then each named parameter set in the file's order
/// (SetPhysicsParameter's checks). Names left out keep their defaults, so the JSON of an older
/// version (fewer parameters, e.g. `contact.friction` before the per-pair coefficients) reads
/// as the configuration it ran. @throws std::invalid_argument "SOURCE: …" (not JSON, not an
/// object, a value not a number, an unknown name, a value out of bounds).
[[nodiscard]] sim::TrialConfig PhysicsFromJson(std::string_view json, std::string_view source);

/// Whether a sweep stored with `stored_json` (its PhysicsJson, empty for a store from before
/// the physics were recorded: the defaults) ran with `config`: compared as configurations, not
/// as text, so a sweep stored by an older version with fewer parameters matches.
[[nodiscard]] bool SameStoredPhysics(std::string_view stored_json, const sim::TrialConfig& config);

/// The parameters whose value differs from the default configuration's, "NAME=VALUE" joined
/// by ", " (empty when none): for reports and progress lines.
[[nodiscard]] std::string PhysicsChanges(const sim::TrialConfig& config);

}  // namespace vsg::analysis
