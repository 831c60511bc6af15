// vsgrasp_make_allegro_plan OUT.json [OBJECT]
//
// Writes the Allegro Hand V4 thumb–index pinch from above of an upright cylinder (default the
// glue stick) as a grasp-plan JSON: the plan `vsgrasp execute --hand allegro-v4` runs and the
// scene `vsgrasp emulate` simulates. The planning itself (planner IK on a grid of object
// placements, preshape back-off, springs) is cli::MakeAllegroGraspPlan in cli/sim_emulator.cc,
// shared with the hardware-in-the-loop test; see its comment for the choices. Deterministic:
// the same models give the same bytes.

#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cli/sim_emulator.h"
#include "datasets/catalogue.h"
#include "model/grasp_plan.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || std::string_view(argv[1]) == "--help") {
    std::cerr << "usage: vsgrasp_make_allegro_plan OUT.json [OBJECT]\n"
                 "Writes the allegro-v4 thumb-index pinch of OBJECT (an upright cylinder, default "
                 "glue-stick) as a grasp plan.\n";
    return argc >= 2 && std::string_view(argv[1]) == "--help" ? 0 : 2;
  }
  try {
    const vsg::datasets::LoadedHand hand = vsg::datasets::LoadHand("allegro-v4");
    const vsg::datasets::LoadedObject object =
        vsg::datasets::LoadObject(argc == 3 ? argv[2] : "glue-stick");
    const vsg::model::GraspPlan plan = vsg::cli::MakeAllegroGraspPlan(
        hand.hand, hand.sha256, object.object, object.sha256, &std::cout);
    std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
    out << vsg::model::ToJson(plan);
    out.close();
    if (!out) throw std::runtime_error(std::string("cannot write ") + argv[1]);
    std::cout << "wrote " << argv[1] << "\n";
  } catch (const std::exception& e) {
    std::cerr << "vsgrasp_make_allegro_plan: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
