#include "planner/collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "model/format.h"
#include "model/kinematics.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using model::CollisionShape;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void RequirePose(const Isometry3d& X, const char* what, const char* name) {
  const auto& M = X.matrix();
  if (!M.allFinite()) {
    throw std::invalid_argument(std::string("HandCollisionChecker::") + what + ": " + name +
                                " is not finite");
  }
  const Eigen::Matrix3d R = X.linear();
  const double error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > 1e-9 || R.determinant() < 0.0 || M.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw std::invalid_argument(std::string("HandCollisionChecker::") + what + ": " + name +
                                " is not a rigid transform (rotation off orthonormal by " +
                                model::FormatG(error) + ", determinant " +
                                model::FormatG(R.determinant()) + ")");
  }
}

// One hand collision shape and its FCL object (posed in the object frame O per query).
struct Shape {
  int link{-1};
  int shape{-1};
  int finger{-1};
  bool fingertip{false};
  CollisionShape::Kind kind{CollisionShape::Kind::kSphere};
  Isometry3d X_LG{Isometry3d::Identity()};
  double radius_m{0.0};
  double length_m{0.0};
  Vector3d box_size_m{Vector3d::Zero()};
  std::unique_ptr<fcl::CollisionObjectd> fcl_object;
  // Per query.
  Isometry3d X_WG{Isometry3d::Identity()};
  Isometry3d X_OG{Isometry3d::Identity()};
};

// Lowest point of a shape in W (its support point in −z) with the frame G at X_WG.
Vector3d LowestPoint_W(const Shape& s) {
  const Eigen::Matrix3d& R = s.X_WG.linear();
  const Vector3d c = s.X_WG.translation();
  switch (s.kind) {
    case CollisionShape::Kind::kSphere:
      return c - s.radius_m * Vector3d::UnitZ();
    case CollisionShape::Kind::kBox: {
      Vector3d p = c;
      for (int k = 0; k < 3; ++k) {
        const double sign = R(2, k) > 0.0 ? -1.0 : 1.0;
        p += sign * 0.5 * s.box_size_m[k] * R.col(k);
      }
      return p;
    }
    case CollisionShape::Kind::kCylinder: {
      const Vector3d a = R.col(2);
      Vector3d p = c - (a.z() > 0.0 ? 1.0 : -1.0) * 0.5 * s.length_m * a;
      const Vector3d down = -Vector3d::UnitZ() + a.z() * a;  // −z without its axial part
      if (down.norm() > 0.0) p += s.radius_m * down.normalized();
      return p;
    }
  }
  return c;
}

// The point of the solid shape nearest to p_G (p_G itself when inside), in G.
Vector3d ProjectOntoShape_G(const Shape& s, const Vector3d& p_G) {
  switch (s.kind) {
    case CollisionShape::Kind::kSphere: {
      const double n = p_G.norm();
      return n <= s.radius_m ? p_G : Vector3d(s.radius_m / n * p_G);
    }
    case CollisionShape::Kind::kBox:
      return p_G.cwiseMax(-0.5 * s.box_size_m).cwiseMin(0.5 * s.box_size_m);
    case CollisionShape::Kind::kCylinder: {
      Vector3d q = p_G;
      const double rho = std::hypot(q.x(), q.y());
      if (rho > s.radius_m) q.head<2>() *= s.radius_m / rho;
      q.z() = std::clamp(q.z(), -0.5 * s.length_m, 0.5 * s.length_m);
      return q;
    }
  }
  return p_G;
}

}  // namespace

void ValidateCollisionConfig(const CollisionConfig& config) {
  if (!std::isfinite(config.table_z_m)) {
    throw std::invalid_argument("CollisionConfig: table_z_m = " + model::FormatG(config.table_z_m) +
                                " must be finite");
  }
}

void ValidateCollisionQuery(const CollisionQuery& query, const model::Hand& hand) {
  if (!std::isfinite(query.contact_tolerance_m) || query.contact_tolerance_m < 0.0) {
    throw std::invalid_argument(
        "CollisionQuery: contact_tolerance_m = " + model::FormatG(query.contact_tolerance_m) +
        " must be finite and non-negative");
  }
  for (int f = hand.num_fingers(); f < model::kMaxFingers; ++f) {
    if (query.contact_fingers[static_cast<std::size_t>(f)]) {
      throw std::invalid_argument("CollisionQuery: contact_fingers[" + std::to_string(f) +
                                  "] is set but the hand has " +
                                  std::to_string(hand.num_fingers()) + " fingers");
    }
  }
}

std::string_view ToString(CollisionBody body) { return kCollisionBodyNames.Name(body); }

std::string Describe(const model::Hand& hand, const CollisionPair& pair) {
  const model::Link& link = hand.links()[static_cast<std::size_t>(pair.link)];
  return "link '" + link.name + "' collision '" +
         link.collisions[static_cast<std::size_t>(pair.shape)].name + "' vs " +
         std::string(ToString(pair.body));
}

std::string Describe(const model::Hand& hand, const FingerClearanceReport& report) {
  auto shape = [&](const CollisionPair& p) {
    if (p.link < 0) return std::string("nothing");
    const model::Link& link = hand.links()[static_cast<std::size_t>(p.link)];
    return "link '" + link.name + "' collision '" +
           link.collisions[static_cast<std::size_t>(p.shape)].name + "'";
  };
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << shape(report.a) << " vs " << shape(report.b) << " "
    << report.distance_m * 1000.0 << " mm apart";
  return s.str();
}

struct HandCollisionChecker::Impl {
  const model::Hand* hand;
  const ObjectGeometry* object;
  CollisionConfig config;
  model::HandKinematics kinematics;
  std::vector<Shape> shapes;
  std::unique_ptr<fcl::CollisionObjectd> fcl_object;
  fcl::AABBd object_aabb;

  Impl(const model::Hand& h, const ObjectGeometry& o, const CollisionConfig& c)
      : hand(&h), object(&o), config(c), kinematics(h) {}

  void Validate(const Eigen::Ref<const model::HandVector>& q, const Isometry3d& X_WH,
                const Isometry3d& X_WO, const CollisionQuery& query, const char* what) const;
  // Poses every shape for (q, X_WH, X_WO).
  void Pose(const Eigen::Ref<const model::HandVector>& q, const Isometry3d& X_WH,
            const Isometry3d& X_WO);
  bool Allowed(const Shape& s, const CollisionQuery& query) const {
    return s.fingertip && query.contact_fingers[static_cast<std::size_t>(s.finger)];
  }
  double FingertipGap(const Shape& s) const {
    return object->FindClosestPoint(s.X_OG.translation()).signed_distance_m - s.radius_m;
  }
  bool AabbTouchesObject(const Shape& s) const {
    return s.fcl_object->getAABB().overlap(object_aabb);
  }
  bool CollidesWithObject(const Shape& s) const;
  CollisionReport Check(const CollisionQuery& query);
};

void HandCollisionChecker::Impl::Validate(const Eigen::Ref<const model::HandVector>& q,
                                          const Isometry3d& X_WH, const Isometry3d& X_WO,
                                          const CollisionQuery& query, const char* what) const {
  if (q.size() != hand->num_coordinates()) {
    throw std::invalid_argument(std::string("HandCollisionChecker::") + what + ": q has " +
                                std::to_string(q.size()) + " entries, hand '" + hand->name() +
                                "' has " + std::to_string(hand->num_coordinates()) +
                                " coordinates");
  }
  for (int k = 0; k < q.size(); ++k) {
    if (!std::isfinite(q[k])) {
      throw std::invalid_argument(std::string("HandCollisionChecker::") + what + ": q[" +
                                  std::to_string(k) + "] = " + model::FormatG(q[k]) +
                                  " must be finite");
    }
  }
  RequirePose(X_WH, what, "X_WH");
  RequirePose(X_WO, what, "X_WO");
  ValidateCollisionQuery(query, *hand);
}

void HandCollisionChecker::Impl::Pose(const Eigen::Ref<const model::HandVector>& q,
                                      const Isometry3d& X_WH, const Isometry3d& X_WO) {
  kinematics.Update(q);
  const Isometry3d X_OW = X_WO.inverse();
  for (Shape& s : shapes) {
    s.X_WG = X_WH * kinematics.X_HL(s.link) * s.X_LG;
    s.X_OG = X_OW * s.X_WG;
    s.fcl_object->setTransform(s.X_OG);
    s.fcl_object->computeAABB();
  }
}

bool HandCollisionChecker::Impl::CollidesWithObject(const Shape& s) const {
  if (!AabbTouchesObject(s)) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  if (fcl::collide(s.fcl_object.get(), fcl_object.get(), request, result) > 0) return true;
  // No surface contact: the shape is wholly outside or wholly inside the closed object.
  return object->Contains(s.X_OG.translation());
}

CollisionReport HandCollisionChecker::Impl::Check(const CollisionQuery& query) {
  CollisionReport report;
  report.fingertip_gap_m.fill(kNaN);
  for (const Shape& s : shapes) {
    if (Allowed(s, query))
      report.fingertip_gap_m[static_cast<std::size_t>(s.finger)] = FingertipGap(s);
  }
  auto add = [&](const Shape& s, CollisionBody body) {
    report.pairs.push_back({s.link, s.shape, s.finger, s.fingertip, body});
    return query.stop_at_first;
  };
  if (config.table) {
    for (const Shape& s : shapes) {
      if (LowestPoint_W(s).z() < config.table_z_m && add(s, CollisionBody::kTable)) return report;
    }
  }
  for (const Shape& s : shapes) {
    const bool hit = Allowed(s, query)
                         ? report.fingertip_gap_m[static_cast<std::size_t>(s.finger)] <
                               -query.contact_tolerance_m
                         : CollidesWithObject(s);
    if (hit && add(s, CollisionBody::kObject)) return report;
  }
  return report;
}

HandCollisionChecker::HandCollisionChecker(const model::Hand& hand, const ObjectGeometry& object,
                                           const CollisionConfig& config) {
  ValidateCollisionConfig(config);
  impl_ = std::make_unique<Impl>(hand, object, config);
  Impl& m = *impl_;
  // Which finger moves each link.
  std::vector<int> link_finger(hand.links().size(), -1);
  for (int f = 0; f < hand.num_fingers(); ++f) {
    for (int j : hand.fingers()[static_cast<std::size_t>(f)].chain) {
      link_finger[static_cast<std::size_t>(hand.joints()[static_cast<std::size_t>(j)].child_link)] =
          f;
    }
  }
  for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
    const model::Link& link = hand.links()[static_cast<std::size_t>(l)];
    for (int c = 0; c < static_cast<int>(link.collisions.size()); ++c) {
      const CollisionShape& cs = link.collisions[static_cast<std::size_t>(c)];
      const std::string where =
          "HandCollisionChecker: link '" + link.name + "' collision '" + cs.name + "'";
      auto positive = [&](double v, const char* field) {
        if (!std::isfinite(v) || v <= 0.0) {
          throw std::invalid_argument(where + ": " + field + " = " + model::FormatG(v) +
                                      " must be finite and positive");
        }
      };
      Shape s;
      s.link = l;
      s.shape = c;
      s.finger = link_finger[static_cast<std::size_t>(l)];
      s.kind = cs.kind;
      s.X_LG = cs.X_LG;
      s.radius_m = cs.radius_m;
      s.length_m = cs.length_m;
      s.box_size_m = cs.box_size_m;
      std::shared_ptr<fcl::CollisionGeometryd> geometry;
      switch (cs.kind) {
        case CollisionShape::Kind::kSphere:
          positive(cs.radius_m, "radius_m");
          geometry = std::make_shared<fcl::Sphered>(cs.radius_m);
          break;
        case CollisionShape::Kind::kBox:
          for (int k = 0; k < 3; ++k) positive(cs.box_size_m[k], "box_size_m");
          geometry = std::make_shared<fcl::Boxd>(cs.box_size_m);
          break;
        case CollisionShape::Kind::kCylinder:
          positive(cs.radius_m, "radius_m");
          positive(cs.length_m, "length_m");
          geometry = std::make_shared<fcl::Cylinderd>(cs.radius_m, cs.length_m);
          break;
      }
      if (s.finger >= 0) {
        const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(s.finger)];
        s.fingertip = l == finger.tip_link && cs.kind == CollisionShape::Kind::kSphere &&
                      cs.name == "fingertip";
      }
      s.fcl_object = std::make_unique<fcl::CollisionObjectd>(geometry);
      m.shapes.push_back(std::move(s));
    }
  }
  // The object mesh, in its own frame O (the hand shapes are posed in O per query).
  const model::TriangleMesh& mesh = object.mesh();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  bvh->addSubModel(vertices, triangles);
  bvh->endModel();
  bvh->computeLocalAABB();
  m.fcl_object = std::make_unique<fcl::CollisionObjectd>(bvh);
  m.fcl_object->computeAABB();
  m.object_aabb = m.fcl_object->getAABB();
}

HandCollisionChecker::~HandCollisionChecker() = default;
HandCollisionChecker::HandCollisionChecker(HandCollisionChecker&&) noexcept = default;
HandCollisionChecker& HandCollisionChecker::operator=(HandCollisionChecker&&) noexcept = default;

const model::Hand& HandCollisionChecker::hand() const { return *impl_->hand; }
const CollisionConfig& HandCollisionChecker::config() const { return impl_->config; }
int HandCollisionChecker::num_shapes() const { return static_cast<int>(impl_->shapes.size()); }

CollisionReport HandCollisionChecker::CheckCollision(const Eigen::Ref<const model::HandVector>& q,
                                                     const Eigen::Isometry3d& X_WH,
                                                     const Eigen::Isometry3d& X_WO,
                                                     const CollisionQuery& query) {
  impl_->Validate(q, X_WH, X_WO, query, "CheckCollision");
  impl_->Pose(q, X_WH, X_WO);
  return impl_->Check(query);
}

DistanceReport HandCollisionChecker::CalcMinimumDistance(
    const Eigen::Ref<const model::HandVector>& q, const Eigen::Isometry3d& X_WH,
    const Eigen::Isometry3d& X_WO, const CollisionQuery& query) {
  Impl& m = *impl_;
  m.Validate(q, X_WH, X_WO, query, "CalcMinimumDistance");
  m.Pose(q, X_WH, X_WO);
  DistanceReport best;
  auto pair_of = [](const Shape& s, CollisionBody body) {
    return CollisionPair{s.link, s.shape, s.finger, s.fingertip, body};
  };
  if (m.config.table) {
    for (const Shape& s : m.shapes) {
      const Vector3d low = LowestPoint_W(s);
      const double d = std::max(0.0, low.z() - m.config.table_z_m);
      if (d < best.distance_m) {
        best.distance_m = d;
        best.closest = pair_of(s, CollisionBody::kTable);
        best.p_W_hand_m = low;
        best.p_W_other_m = Vector3d(low.x(), low.y(), m.config.table_z_m);
      }
    }
  }
  // Object: shapes by ascending lower bound (distance between the shape's and the object's
  // axis-aligned boxes in O).
  std::vector<std::pair<double, int>> order;
  for (int i = 0; i < static_cast<int>(m.shapes.size()); ++i) {
    const Shape& s = m.shapes[static_cast<std::size_t>(i)];
    if (m.Allowed(s, query)) continue;
    order.emplace_back(s.fcl_object->getAABB().distance(m.object_aabb), i);
  }
  std::sort(order.begin(), order.end());
  const Isometry3d& X_WO_ref = X_WO;
  for (const auto& [lower_bound, i] : order) {
    if (lower_bound >= best.distance_m) break;
    const Shape& s = m.shapes[static_cast<std::size_t>(i)];
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    fcl::DistanceResultd result;
    // Mesh first: FCL 0.7 then returns the mesh's nearest point in the common frame (here O).
    // Its point on the shape is not reliably in that frame (the sphere–triangle routine returns
    // it in the sphere's frame), so the shape's point is recomputed: it is the projection of
    // the mesh point onto the convex shape.
    fcl::distance(m.fcl_object.get(), s.fcl_object.get(), request, result);
    double d = result.min_distance;
    Vector3d p_other_O = result.nearest_points[0];
    Vector3d p_hand_O = s.X_OG * ProjectOntoShape_G(s, s.X_OG.inverse() * p_other_O);
    // GJK (box, cylinder) stops within its tolerance (1e-6); the distance between the two
    // points is attained, so it is reported instead, consistent with the points.
    if (d > 0.0) d = (p_hand_O - p_other_O).norm();
    if (d <= 0.0 || (m.AabbTouchesObject(s) && m.object->Contains(s.X_OG.translation()))) {
      // Intersecting the surface, or wholly inside: in collision.
      d = 0.0;
      if (result.min_distance > 0.0) {
        p_hand_O = s.X_OG.translation();
        p_other_O = p_hand_O;
      }
    }
    if (d < best.distance_m) {
      best.distance_m = d;
      best.closest = pair_of(s, CollisionBody::kObject);
      best.p_W_hand_m = X_WO_ref * p_hand_O;
      best.p_W_other_m = X_WO_ref * p_other_O;
    }
  }
  return best;
}

FingerClearanceReport HandCollisionChecker::CalcFingerClearance(
    const Eigen::Ref<const model::HandVector>& q) {
  Impl& m = *impl_;
  m.Validate(q, Isometry3d::Identity(), Isometry3d::Identity(), CollisionQuery{},
             "CalcFingerClearance");
  m.Pose(q, Isometry3d::Identity(), Isometry3d::Identity());
  FingerClearanceReport best;
  std::vector<std::pair<double, std::pair<int, int>>> order;
  const int n = static_cast<int>(m.shapes.size());
  for (int i = 0; i < n; ++i) {
    const Shape& a = m.shapes[static_cast<std::size_t>(i)];
    if (a.finger < 0) continue;
    for (int j = i + 1; j < n; ++j) {
      const Shape& b = m.shapes[static_cast<std::size_t>(j)];
      if (b.finger < 0 || b.finger == a.finger) continue;
      order.emplace_back(a.fcl_object->getAABB().distance(b.fcl_object->getAABB()),
                         std::pair{i, j});
    }
  }
  std::sort(order.begin(), order.end());
  auto pair_of = [](const Shape& s) {
    return CollisionPair{s.link, s.shape, s.finger, s.fingertip, CollisionBody::kObject};
  };
  for (const auto& [lower_bound, ij] : order) {
    if (lower_bound >= best.distance_m) break;
    const Shape& a = m.shapes[static_cast<std::size_t>(ij.first)];
    const Shape& b = m.shapes[static_cast<std::size_t>(ij.second)];
    double d = 0.0;
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    if (fcl::collide(a.fcl_object.get(), b.fcl_object.get(), creq, cres) == 0) {
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      fcl::distance(a.fcl_object.get(), b.fcl_object.get(), request, result);
      d = std::max(0.0, result.min_distance);
    }
    if (d < best.distance_m) {
      best.distance_m = d;
      best.a = pair_of(a);
      best.b = pair_of(b);
    }
  }
  return best;
}

PathCheckResult HandCollisionChecker::CheckPath(std::span<const HandWaypoint> path,
                                                const Eigen::Isometry3d& X_WO,
                                                const CollisionQuery& query,
                                                const PathResolution& resolution) {
  Impl& m = *impl_;
  if (path.empty()) {
    throw std::invalid_argument("HandCollisionChecker::CheckPath: the path has no waypoint");
  }
  if (!std::isfinite(resolution.max_step_m) || resolution.max_step_m <= 0.0 ||
      !std::isfinite(resolution.max_step_rad) || resolution.max_step_rad <= 0.0) {
    throw std::invalid_argument("HandCollisionChecker::CheckPath: resolution max_step_m = " +
                                model::FormatG(resolution.max_step_m) +
                                ", max_step_rad = " + model::FormatG(resolution.max_step_rad) +
                                " must be finite and positive");
  }
  for (const HandWaypoint& w : path) m.Validate(w.q, w.X_WH, X_WO, query, "CheckPath");
  PathCheckResult out;
  auto check = [&](const HandWaypoint& sample, int segment, double fraction) {
    m.Pose(sample.q, sample.X_WH, X_WO);
    CollisionQuery first = query;
    first.stop_at_first = true;
    ++out.samples_checked;
    CollisionReport report = m.Check(first);
    if (!report.in_collision()) return false;
    out.collision_free = false;
    out.segment = segment;
    out.fraction = fraction;
    out.sample = sample;
    out.report = std::move(report);
    return true;
  };
  if (check(path[0], 0, 0.0)) return out;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const HandWaypoint& a = path[k];
    const HandWaypoint& b = path[k + 1];
    double steps = 1.0;
    for (int c = 0; c < a.q.size(); ++c) {
      const bool prismatic = m.hand->coordinate_joint(c).type == model::JointType::kPrismatic;
      steps = std::max(steps, std::abs(b.q[c] - a.q[c]) /
                                  (prismatic ? resolution.max_step_m : resolution.max_step_rad));
    }
    const Eigen::Quaterniond qa(a.X_WH.linear()), qb(b.X_WH.linear());
    steps = std::max(steps,
                     (b.X_WH.translation() - a.X_WH.translation()).norm() / resolution.max_step_m);
    steps = std::max(steps, qa.angularDistance(qb) / resolution.max_step_rad);
    const int n = static_cast<int>(std::ceil(steps - 1e-12));
    for (int j = 1; j <= n; ++j) {
      const double s = static_cast<double>(j) / n;
      HandWaypoint sample;
      sample.q = a.q + s * (b.q - a.q);
      sample.X_WH.linear() = qa.slerp(s, qb).toRotationMatrix();
      sample.X_WH.translation() =
          a.X_WH.translation() + s * (b.X_WH.translation() - a.X_WH.translation());
      if (check(sample, static_cast<int>(k), s)) return out;
    }
  }
  return out;
}

}  // namespace vsg::planner
