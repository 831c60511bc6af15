#pragma once
/// @file
/// Internal to vsgrasp::sim (includes Simbody; compiled as C++17 without NDEBUG, see
/// sim/CMakeLists.txt): the plant behind Plant's pimpl (sim/plant.cc). It runs what
/// PlantBuilder built (sim/plant_builder.h): the integrator, the bristle pool's slots, the
/// sensors and the contact summary, the external forces and the counters.

#include <SimTKsimbody.h>

#include <Eigen/Core>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sim/bristle_pool.h"
#include "sim/plant.h"
#include "sim/plant_builder.h"
#include "sim/plant_internal.h"

namespace vsg::sim {

struct Plant::Impl {
  using MobilizedBody = internal::MobilizedBody;
  using SpatialVec = internal::SpatialVec;
  using Stage = internal::Stage;
  using State = internal::State;
  using Vec3 = internal::Vec3;

  /// Builds the plant (internal::PlantBuilder) with a lazy bristle pool of pool_slots slots
  /// (PlantConfig::bristle_pool_pairs at first) and starts its integrator; pool_overflow when
  /// the pairs within reach at the start do not fit (the caller builds again with more).
  Impl(const model::Hand& h, const model::Object& o, const PlantConfig& c,
       const PlantInitialState& init, int pool_slots);

  void Sample();
  void Summarize();
  void SummarizeSimbody(SimTK::Vector_<SpatialVec>& F_hand);
  void SummarizePlant(SimTK::Vector_<SpatialVec>& F_hand);
  // Fills summary.finger_force_W_N and finger_contact_point_W_m from the scratch sums.
  void SummarizeFingerForces();

  const State& state() const { return stepper ? stepper->state() : integ->getState(); }
  State& upd_state() { return stepper ? stepper->upd_state() : integ->updAdvancedState(); }
  void Restart(Stage stage) {
    if (stepper) {
      stepper->Invalidate();
    } else {
      integ->reinitialize(stage, false);
    }
    ++restarts;
  }
  // The integrator of sys->integrator (the plant's own stepper or one of Simbody's).
  void MakeIntegrator();
  // The integrator in use (stepper, or Simbody's integ): start from s, its counters.
  void InitializeIntegrator(const State& s);
  // A PlantStepper on this system. @throws std::invalid_argument without the locked hand.
  std::unique_ptr<internal::PlantStepper> MakeStepper() const;
  long IntegratorSteps() const { return stepper ? stepper->steps() : integ->getNumStepsTaken(); }
  long IntegratorEvaluations() const {
    return stepper ? stepper->evaluations() : integ->getNumRealizations();
  }
  long IntegratorErrorTestFailures() const {
    return stepper ? stepper->error_test_failures() : integ->getNumErrorTestFailures();
  }
  long IntegratorConvergenceFailures() const {
    return stepper ? 0 : integ->getNumConvergenceTestFailures();
  }
  // The bristle pool's hand-out and take-back (internal::BristlePool::Update) at s, the
  // released slots zeroed in the integrator's state; false when the pool ran out.
  bool UpdateBristleSlots(const State& s, bool release);
  // The pool size to rebuild this plant with.
  int pool_slots() const { return bristles.lazy() ? bristles.slots() : cfg.bristle_pool_pairs; }
  // Takes over a running plant's state, slots and counters (this one built with the same or,
  // when pool_grown, a larger pool) and starts its integrator from that state.
  void AdoptRunState(const Impl& old, bool pool_grown);

  model::Hand hand;
  model::Object object;
  PlantConfig cfg;
  PlantInitialState initial;
  ArmTrajectory arm;  // read by the palm's prescribed motion and the stepper

  std::unique_ptr<internal::PlantSystem> sys;
  std::unique_ptr<SimTK::Integrator> integ;         // Simbody's, or
  std::unique_ptr<internal::PlantStepper> stepper;  // the plant's own (kPlantRungeKutta3)
  internal::BristlePool bristles;
  bool pool_overflow{false};  // the initial assignment did not fit

  /// Counters of the plants this one took over from (AdoptRunState), for stats().
  PlantStats base;
  long tick{0};
  long restarts{0};
  bool diverged{false};
  std::string last_error;

  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  PlantSample sample;
  ContactSummary summary;
  model::HandVector tau_ext_filtered;
  struct ExternalForce {
    int body;  // index into bodies, or −1: the object
    Vec3 p_B;
    Vec3 f_G;
  };
  std::vector<ExternalForce> external_forces;

  // Summarize's buffers.
  SimTK::Vector_<SpatialVec> F_hand_scratch;
  internal::Vector f_u_scratch;
  std::vector<Vec3> finger_sum_scratch;
  std::vector<Vec3> finger_point_sum_scratch;  // Σ |F| p per finger [N·m]
  std::vector<double> finger_weight_scratch;   // Σ |F| per finger [N]
};

}  // namespace vsg::sim
