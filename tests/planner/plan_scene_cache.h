#pragma once
// Built-in hands and objects for the planner tests that plan many grasps, each loaded once per
// test process (datasets::LoadHand / LoadObject parse URDFs and meshes).

#include <map>
#include <string>

#include "datasets/catalogue.h"

namespace vsg::planner::test {

// Planning in sanitizer builds is 10-30x slower than in Release.
constexpr double kTestTimeout_s = 600.0;

struct Loaded {
  datasets::LoadedHand hand;
  datasets::LoadedObject object;
};

// The built-in `hand` and `object`, loaded on first use. Not thread safe.
inline const Loaded& Load(const std::string& hand, const std::string& object) {
  static std::map<std::string, Loaded> cache;
  const std::string key = hand + "/" + object;
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, Loaded{datasets::LoadHand(hand), datasets::LoadObject(object)}).first;
  }
  return it->second;
}

}  // namespace vsg::planner::test
