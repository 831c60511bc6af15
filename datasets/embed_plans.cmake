# Writes OUT: a C++ file defining vsg::datasets::internal::BuiltinPlanJsons(), the built-in grasp
# plans as (name, JSON text) pairs sorted by name. PLANS lists the names, each the path of a file
# DIR/<name>.json relative to DIR without the extension (e.g. dlr-hit-ii/glue-stick/2-finger-top).
set(names ${PLANS})
list(SORT names)
set(body "#include <string_view>\n#include <utility>\n#include <vector>\n\nnamespace vsg::datasets::internal {\n\nconst std::vector<std::pair<std::string_view, std::string_view>>& BuiltinPlanJsons() {\n  static const std::vector<std::pair<std::string_view, std::string_view>> kPlans = {\n")
foreach(name ${names})
  file(READ "${DIR}/${name}.json" text)
  string(FIND "${text}" ")vsgplan\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${name}.json contains the raw-string delimiter )vsgplan\"")
  endif()
  string(APPEND body "      {\"${name}\", R\"vsgplan(${text})vsgplan\"},\n")
endforeach()
string(APPEND body "  };\n  return kPlans;\n}\n\n}  // namespace vsg::datasets::internal\n")
file(WRITE "${OUT}" "${body}")
