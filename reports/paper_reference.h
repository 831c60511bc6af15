#pragma once
/// @file
/// The reference figures of Chen, Ott and Lii (overhead grasps with the DLR/HIT II, paper §4 and
/// Fig. 5; DESIGN.md "Coverage") that a report puts beside a sweep's metrics.

#include <array>
#include <string_view>

namespace vsg::reports {

/// One set-up of the paper's coverage study.
struct PaperCoverageFigure {
  std::string_view setup;              ///< e.g. "2-finger, φ30 mm glue stick"
  int fingers = 0;                     ///< fingers in the grasp
  std::string_view object_keyword;     ///< lower-case word an object name must contain to match
  double area_increase_percent = 0.0;  ///< adaptive over non-adaptive area increase [%]
  std::string_view non_adaptive;       ///< the paper's statement on the non-adaptive grasp
  std::string_view adaptive;           ///< the paper's statement on the adaptive grasp
};

/// The three set-ups of the paper's Fig. 5.
inline constexpr std::array<PaperCoverageFigure, 3> kPaperCoverageFigures{{
    {"2-finger, \u03c630 mm glue stick", 2, "glue", 333.0, "fails at 15 mm",
     "tolerates up to 45 mm"},
    {"3-finger, \u03c630 mm glue stick", 3, "glue", 391.0, "fails at 15 mm",
     "tolerates up to 45 mm"},
    {"5-finger, \u03c650 mm spray bottle", 5, "spray", 246.0, "tolerates 20 mm",
     "tolerates up to 35 mm"},
}};

/// The paper's object-set result: 10 everyday objects at random poses.
struct PaperObjectSetFigure {
  int adaptive_successes = 231;
  int non_adaptive_successes = 188;
  int trials = 240;
  int objects = 10;
};
inline constexpr PaperObjectSetFigure kPaperObjectSet{};

}  // namespace vsg::reports
