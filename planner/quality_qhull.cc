/// @file
/// The qhull reference for the grasp quality metrics: the full convex hull (GraspIt's method).

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "planner/quality_internal.h"

namespace vsg::planner::internal {
namespace {

/// What the C part of the computation returns (plain data only: qhull reports errors by
/// longjmp, which must not cross C++ objects with destructors).
struct QhullRaw {
  int exitcode{0};
  int area_failed{0};
  int num_facets{0};
  double min_distance{0.0};  // smallest −offset over the facets (origin distance if inside)
  double volume{0.0};
};

void RunQhullRaw(qhT* qh, int d, int n, coordT* coords, FILE* errfile, QhullRaw* raw) {
  char command[] = "qhull";
  qh_zero(qh, errfile);
  raw->exitcode = qh_new_qhull(qh, d, n, coords, False, command, nullptr, errfile);
  if (raw->exitcode != 0) return;
  qh->NOerrexit = False;
  if (setjmp(qh->errexit) != 0) {
    qh->NOerrexit = True;
    raw->area_failed = 1;
    return;
  }
  qh_getarea(qh, qh->facet_list);
  qh->NOerrexit = True;
  raw->volume = qh->totvol;
  facetT* facet = nullptr;
  bool first = true;
  FORALLfacets {
    ++raw->num_facets;
    const double distance = -facet->offset;
    if (first || distance < raw->min_distance) raw->min_distance = distance;
    first = false;
  }
}

}  // namespace

HullQuality RunQhull(const double* points, int d, int n) {
  std::vector<coordT> coords(points, points + static_cast<size_t>(d) * n);
  double scale = 0.0;
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int k = 0; k < d; ++k)
      s += coords[static_cast<size_t>(i) * d + k] * coords[static_cast<size_t>(i) * d + k];
    scale = std::max(scale, std::sqrt(s));
  }
  char* message = nullptr;
  size_t message_size = 0;
  FILE* errfile = open_memstream(&message, &message_size);
  if (errfile == nullptr) throw std::runtime_error("qhull: cannot open an error stream");
  qhT qh_storage;
  QhullRaw raw;
  RunQhullRaw(&qh_storage, d, n, coords.data(), errfile, &raw);
  qh_freeqhull(&qh_storage, !qh_ALL);
  int curlong = 0;
  int totlong = 0;
  qh_memfreeshort(&qh_storage, &curlong, &totlong);
  std::fclose(errfile);
  const std::string text = message != nullptr ? std::string(message, message_size) : "";
  std::free(message);

  HullQuality q;
  if (raw.exitcode == qh_ERRsingular) return q;  // flat input: not full-dimensional
  if (raw.exitcode != 0 || raw.area_failed != 0) {
    throw std::runtime_error("qhull failed (exit code " + std::to_string(raw.exitcode) +
                             "): " + text.substr(0, 2000));
  }
  q.volume = raw.volume;
  q.num_facets = raw.num_facets;
  if (raw.min_distance > kHullRelTol * scale) {
    q.origin_inside = true;
    q.epsilon = raw.min_distance;
  }
  return q;
}

}  // namespace vsg::planner::internal
