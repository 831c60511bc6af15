#pragma once
// The trial's CSV log (sim::RunTrial's csv_log) read back by the sim tests.

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace vsg::sim::testing {

// The log as columns by header name, each a value per row. A row with more or fewer fields
// than the header is a test failure naming it (and keeps only the fields the header names).
inline std::map<std::string, std::vector<std::string>> ReadCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    std::string cell;
    while (std::getline(h, cell, ',')) names.push_back(cell);
  }
  std::map<std::string, std::vector<std::string>> columns;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    std::size_t fields = 0;
    for (; std::getline(row, cell, ','); ++fields) {
      if (fields < names.size()) columns[names[fields]].push_back(cell);
    }
    EXPECT_EQ(fields, names.size()) << "row with a different number of fields: " << line;
  }
  return columns;
}

}  // namespace vsg::sim::testing
