// Loads the built-in DLR/HIT II from an installed vsgrasp and prints its thumb tip position.
#include <cstdio>

#include "vsgrasp/datasets/catalogue.h"
#include "vsgrasp/model/kinematics.h"

int main() {
  const auto loaded = vsg::datasets::LoadHand("dlr-hit-ii");
  vsg::model::HandKinematics kin(loaded.hand);
  vsg::model::HandVector q = vsg::model::HandVector::Zero(loaded.hand.num_coordinates());
  kin.Update(q);
  std::printf("fingers=%d dof=%d thumb_tip_z_m=%.6f\n", loaded.hand.num_fingers(),
              loaded.hand.num_coordinates(), kin.X_HT(0).translation().z());
  return loaded.hand.num_fingers() == 5 && loaded.hand.num_coordinates() == 15 ? 0 : 1;
}
