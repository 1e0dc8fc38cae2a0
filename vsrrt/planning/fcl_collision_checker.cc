#include "vsrrt/planning/fcl_collision_checker.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <numeric>

#include <fcl/geometry/bvh/BVH_model.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "vsrrt/common/error.h"

namespace vsrrt {

std::string to_string(FclGeometry geometry) {
  return geometry == FclGeometry::kSpheres ? "spheres" : "link_primitives";
}

namespace {

using Object = fcl::CollisionObjectd;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;

// FCL's BVH of a mesh, built once per mesh and shared by every object of it.
std::shared_ptr<fcl::CollisionGeometryd> MeshGeometry(const std::shared_ptr<const TriangleMesh>& mesh) {
  static std::mutex mutex;
  static std::map<const TriangleMesh*, std::pair<std::weak_ptr<const TriangleMesh>, std::shared_ptr<fcl::CollisionGeometryd>>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(mesh.get());
  if (it != cache.end() && !it->second.first.expired()) return it->second.second;
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> points(mesh->vertices.begin(), mesh->vertices.end());
  std::vector<fcl::Triangle> triangles;
  for (const auto& t : mesh->triangles) triangles.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel();
  bvh->addSubModel(points, triangles);
  bvh->endModel();
  cache[mesh.get()] = {mesh, bvh};
  return bvh;
}

std::shared_ptr<fcl::CollisionGeometryd> MakeGeometry(ShapeType type, const Vector3& size, double grow,
                                                      const std::shared_ptr<const TriangleMesh>& mesh = nullptr) {
  switch (type) {
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(size.x() + 2 * grow, size.y() + 2 * grow, size.z() + 2 * grow);
    case ShapeType::kCylinder: return std::make_shared<fcl::Cylinderd>(size[0] + grow, size[1] + 2 * grow);
    case ShapeType::kSphere: return std::make_shared<fcl::Sphered>(size[0] + grow);
    case ShapeType::kMesh: return MeshGeometry(mesh);
  }
  return nullptr;
}

// A convex obstacle as FCL's solid Convex (its triangles as faces), so that a shape inside it collides.
std::shared_ptr<fcl::CollisionGeometryd> ConvexGeometry(const TriangleMesh& mesh) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(mesh.vertices.begin(), mesh.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : mesh.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(mesh.triangles.size()), faces);
}

std::shared_ptr<fcl::CollisionGeometryd> MakeGeometry(const CollisionObject& o, double grow) {
  if (o.type == ShapeType::kMesh && o.convex) return ConvexGeometry(*o.mesh);
  return MakeGeometry(o.type, o.size, grow, o.mesh);
}


}  // namespace

std::optional<double> FclPenetration(const CollisionObject& a, const CollisionObject& b, double extra_padding) {
  // A mesh cannot grow: the other object takes its share of the padding (two meshes: none).
  double grow_a = a.padding + extra_padding, grow_b = b.padding;
  if (a.type == ShapeType::kMesh) {
    grow_b += grow_a;
    grow_a = 0;
  }
  if (b.type == ShapeType::kMesh) {
    grow_a += grow_b;
    grow_b = 0;
  }
  Object oa(MakeGeometry(a, grow_a), fcl::Transform3d(a.X_WO.matrix()));
  Object ob(MakeGeometry(b, grow_b), fcl::Transform3d(b.X_WO.matrix()));
  fcl::CollisionRequestd request;
  request.enable_contact = true;
  request.num_max_contacts = 1;
  fcl::CollisionResultd result;
  fcl::collide(&oa, &ob, request, result);
  if (!result.isCollision()) return std::nullopt;
  return result.numContacts() > 0 ? std::max(0.0, result.getContact(0).penetration_depth) : 0.0;
}

struct FclLinkShapes::Impl {
  struct Part {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;       // for obstacles (ungrown)
    std::shared_ptr<fcl::CollisionGeometryd> self_geometry;  // grown by the self padding (meshes: ungrown)
    RigidTransform X_LS;
    bool mesh = false;
  };
  std::vector<std::vector<Part>> links;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> obstacles;  // grown by link + own padding
  std::vector<fcl::Transform3d> X_WO;
  double self_padding = 0;

  static fcl::Transform3d Tf(const RigidTransform& X) {
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = X.R;
    T.translation() = X.p;
    return T;
  }
  static bool Collide(const fcl::CollisionGeometryd* a, const fcl::Transform3d& Ta, const fcl::CollisionGeometryd* b,
                      const fcl::Transform3d& Tb) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    return fcl::collide(a, Ta, b, Tb, request, result) > 0;
  }
  // True when the shapes are closer than `clearance` [m] (or touch).
  static bool Closer(const fcl::CollisionGeometryd* a, const fcl::Transform3d& Ta, const fcl::CollisionGeometryd* b,
                     const fcl::Transform3d& Tb, double clearance) {
    if (Collide(a, Ta, b, Tb)) return true;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(a, Ta, b, Tb, request, result);
    return result.min_distance < clearance;
  }
};

FclLinkShapes::FclLinkShapes(const RobotCollisionModel& model, const std::vector<CollisionObject>& obstacles,
                             double link_padding, double self_padding)
    : impl_(std::make_unique<Impl>()) {
  impl_->self_padding = self_padding;
  for (const Link& link : model.robot().links()) {
    std::vector<Impl::Part> parts;
    for (const Shape& shape : link.collision) {
      Impl::Part part;
      part.mesh = shape.type == ShapeType::kMesh;
      part.geometry = MakeGeometry(shape.type, shape.size, 0.0, shape.mesh);
      part.self_geometry = part.mesh ? part.geometry : MakeGeometry(shape.type, shape.size, self_padding, shape.mesh);
      part.X_LS = RigidTransform::FromPose(shape.X_LS);
      parts.push_back(std::move(part));
    }
    impl_->links.push_back(std::move(parts));
  }
  for (const CollisionObject& o : obstacles) {
    impl_->obstacles.push_back(MakeGeometry(o, o.padding + link_padding));
    impl_->X_WO.emplace_back(o.X_WO.matrix());
  }
}

FclLinkShapes::~FclLinkShapes() = default;

bool FclLinkShapes::has_mesh(int link) const {
  for (const auto& part : impl_->links[link])
    if (part.mesh) return true;
  return false;
}

bool FclLinkShapes::LinkHitsObstacle(int link, const RigidTransform& X_WL, int obstacle) const {
  for (const auto& part : impl_->links[link])
    if (Impl::Collide(part.geometry.get(), Impl::Tf(X_WL * part.X_LS), impl_->obstacles[obstacle].get(),
                      impl_->X_WO[obstacle]))
      return true;
  return false;
}

bool FclLinkShapes::LinksHit(int a, const RigidTransform& X_WA, int b, const RigidTransform& X_WB) const {
  for (const auto& pa : impl_->links[a])
    for (const auto& pb : impl_->links[b]) {
      const fcl::Transform3d Ta = Impl::Tf(X_WA * pa.X_LS), Tb = Impl::Tf(X_WB * pb.X_LS);
      // Meshes cannot grow: their padding is a distance (each side's, as the spheres have it).
      const bool hit = (pa.mesh || pb.mesh) && impl_->self_padding > 0
                           ? Impl::Closer(pa.geometry.get(), Ta, pb.geometry.get(), Tb, 2 * impl_->self_padding)
                           : Impl::Collide(pa.self_geometry.get(), Ta, pb.self_geometry.get(), Tb);
      if (hit) return true;
    }
  return false;
}

struct FclCollisionChecker::Impl {
  // What an FCL object stands for.
  struct Info {
    bool is_obstacle = false;
    int obstacle = -1;   // obstacle index
    int link = -1;       // robot link
    int body = -1;       // robot body
    int sphere = -1;     // sphere index (kSpheres)
    bool is_static_primitive = false;
    double padding = 0;  // obstacle padding
    RigidTransform X_BG;  // geometry pose in its body frame (robot)
  };

  std::shared_ptr<const RobotCollisionModel> model;
  FclGeometry geometry;
  std::vector<int> active;  // joints that vary (every movable joint for the whole robot)
  std::vector<CollisionObject> obstacles;
  std::vector<Info> infos;  // indexed by user data
  // Robot objects for the broadphase (radius/size grown by the largest offset in kSpheres mode).
  std::vector<std::unique_ptr<Object>> robot_objects;
  std::vector<std::unique_ptr<Object>> world_objects;
  // kSpheres: exact narrow-phase spheres per robot sphere, by radius offset [m].
  std::vector<std::map<double, std::unique_ptr<Object>>> exact_spheres;
  // kLinkPrimitives: robot primitives grown by the self padding (the broadphase ones are grown by link padding).
  std::vector<std::unique_ptr<Object>> self_objects;
  // Robot objects the active joints move: posed per query, against the static tree and each other.
  std::vector<Object*> moving;
  std::vector<std::pair<Object*, Object*>> moving_pairs;  // the checked self pairs among them
  // Obstacles and the robot objects that never move (posed once at q_fixed): built once, never refitted.
  Manager static_manager;
  CollisionReport fixed_report;  // the static tree's own contacts, found once
  std::vector<int> moving_bodies;  // parents first
  VectorX q_full;
  std::vector<RigidTransform> X_WB;

  // Per query.
  struct Query {
    Impl* impl;
    bool report;
    bool done = false;
    CollisionReport* out;
  };

  const Info& info(const Object* o) const { return infos[reinterpret_cast<std::size_t>(o->getUserData())]; }

  Object* NarrowSphere(int sphere, double offset, const fcl::Transform3d& X) {
    auto& by_offset = exact_spheres[sphere];
    auto it = by_offset.find(offset);
    if (it == by_offset.end()) {
      const double r = model->spheres()[sphere].radius + offset;
      it = by_offset.emplace(offset, std::make_unique<Object>(std::make_shared<fcl::Sphered>(r))).first;
    }
    it->second->setTransform(X);
    return it->second.get();
  }

  // Whether the pair is tested at all (the ACM, and which geometry stands for static links).
  bool Tested(const Info& ia, const Info& ib) const {
    if (ia.is_obstacle && ib.is_obstacle) return false;
    // Static links meet obstacles through their spheres / primitives, not their exact self-collision shapes.
    if (ia.is_obstacle || ib.is_obstacle) return !(ia.is_obstacle ? ib : ia).is_static_primitive;
    if (ia.body == ib.body || model->allowed(ia.body, ib.body) != AllowedReason::kChecked) return false;
    if (model->link_allowed(ia.link, ib.link)) return false;
    if (geometry != FclGeometry::kSpheres) return true;
    if (model->params().exact_static_links) {
      // Static bodies take part in self-collision through their exact primitives only.
      if (!ia.is_static_primitive && model->bodies()[ia.body].is_static) return false;
      if (!ib.is_static_primitive && model->bodies()[ib.body].is_static) return false;
    }
    return !(ia.is_static_primitive && ib.is_static_primitive);
  }

  // The narrow-phase objects of a tested self pair (padded for self-collision).
  std::pair<Object*, Object*> SelfPair(Object* a, Object* b) {
    const Info& ia = info(a);
    const Info& ib = info(b);
    const double self_padding = model->params().self_padding;
    if (geometry == FclGeometry::kSpheres) {
      if (ia.is_static_primitive || ib.is_static_primitive) {
        // Sphere (r + self padding) against the primitive padded by the self padding.
        const bool a_prim = ia.is_static_primitive;
        return {NarrowSphere((a_prim ? ib : ia).sphere, 2 * self_padding, (a_prim ? b : a)->getTransform()),
                a_prim ? a : b};
      }
      return {NarrowSphere(ia.sphere, self_padding, a->getTransform()),
              NarrowSphere(ib.sphere, self_padding, b->getTransform())};
    }
    Object* ra = self_objects[reinterpret_cast<std::size_t>(a->getUserData())].get();
    Object* rb = self_objects[reinterpret_cast<std::size_t>(b->getUserData())].get();
    ra->setTransform(a->getTransform());
    rb->setTransform(b->getTransform());
    return {ra, rb};
  }

  // The narrow-phase objects of a robot-obstacle pair; the obstacle object is grown by its own padding.
  std::pair<Object*, Object*> ObstaclePair(Object* a, Object* b) {
    Object* robot = info(a).is_obstacle ? b : a;
    Object* obstacle = info(a).is_obstacle ? a : b;
    if (geometry != FclGeometry::kSpheres) return {robot, obstacle};  // grown by the link padding
    const double offset = model->params().link_padding + info(obstacle).padding;
    return {NarrowSphere(info(robot).sphere, offset, robot->getTransform()), obstacle};
  }

  // Narrow phase of one candidate pair; returns true when they collide.
  bool Narrow(Object* a, Object* b, double* depth, bool want_depth) {
    const Info& ia = info(a);
    const Info& ib = info(b);
    if (!Tested(ia, ib)) return false;
    const auto [ra, rb] = ia.is_obstacle || ib.is_obstacle ? ObstaclePair(a, b) : SelfPair(a, b);
    fcl::CollisionRequestd request;
    request.enable_contact = want_depth;
    request.num_max_contacts = 1;
    fcl::CollisionResultd result;
    fcl::collide(ra, rb, request, result);
    if (!result.isCollision()) return false;
    if (depth) *depth = want_depth && result.numContacts() > 0 ? result.getContact(0).penetration_depth : 0;
    return true;
  }

  static bool Callback(Object* a, Object* b, void* data) {
    auto* q = static_cast<Query*>(data);
    if (q->done) return true;
    double depth = 0;
    if (!q->impl->Narrow(a, b, &depth, q->report)) return false;
    q->out->in_collision = true;
    if (!q->report) {
      q->done = true;
      return true;
    }
    const Info& ia = q->impl->info(a);
    const Info& ib = q->impl->info(b);
    const auto& links = q->impl->model->robot().links();
    const Info& r = ia.is_obstacle ? ib : ia;
    const Info& o = ia.is_obstacle ? ia : ib;
    CollisionContact c;
    c.link = links[r.link].name;
    c.with_obstacle = o.is_obstacle;
    c.other = o.is_obstacle ? q->impl->obstacles[o.obstacle].name : links[o.link].name;
    c.depth = depth;
    for (auto& e : q->out->contacts)
      if (e.link == c.link && e.other == c.other) {
        e.depth = std::max(e.depth, c.depth);
        return false;
      }
    q->out->contacts.push_back(c);
    return false;
  }

  void Pose(Object* obj) {
    const Info& i = info(obj);
    const RigidTransform X = X_WB[i.body] * i.X_BG;
    obj->setTransform(X.R, X.p);
    obj->computeAABB();
  }

  // Splits the robot objects at q_fixed: the moving ones, their checked pairs, and the static tree.
  void Specialize(const VectorX& q_fixed) {
    const RobotCollisionModel& m = *model;
    q_full = q_fixed;
    m.BodyPoses(q_full.data(), &X_WB);
    for (auto& obj : robot_objects) {
      Pose(obj.get());
      const int body = info(obj.get()).body;
      const bool moves = std::any_of(active.begin(), active.end(), [&](int k) { return m.moves(k, body); });
      if (moves) moving.push_back(obj.get());
      else static_manager.registerObject(obj.get());
    }
    for (auto& obj : world_objects) static_manager.registerObject(obj.get());
    static_manager.setup();
    for (int b = 0; b < static_cast<int>(m.bodies().size()); ++b)
      if (std::any_of(active.begin(), active.end(), [&](int k) { return m.moves(k, b); })) moving_bodies.push_back(b);
    for (std::size_t i = 0; i < moving.size(); ++i)
      for (std::size_t j = i + 1; j < moving.size(); ++j)
        if (Tested(info(moving[i]), info(moving[j]))) moving_pairs.emplace_back(moving[i], moving[j]);
    // Pairs of objects that never move: once, here.
    Query query{this, true, false, &fixed_report};
    static_manager.collide(&query, &Callback);
  }

  void Update(const VectorX& q) {
    for (int k : active) q_full[k] = q[k];
    model->UpdateBodyPoses(q_full.data(), moving_bodies, &X_WB);
    for (Object* obj : moving) Pose(obj);
  }

  // The moving objects against the static tree, then against each other; stops at the first hit
  // unless reporting.
  bool Run(const VectorX& q, bool report, CollisionReport* out) {
    if (q.size() != model->num_joints())
      Throw("FclCollisionChecker: q has {} values, the robot has {} movable joints", q.size(), model->num_joints());
    if (report) *out = fixed_report;
    else if (fixed_report.in_collision) return out->in_collision = true;
    Update(q);
    Query query{this, report, false, out};
    for (Object* obj : moving) {
      static_manager.collide(obj, &query, &Callback);
      if (query.done) return true;
    }
    for (const auto& [a, b] : moving_pairs) {
      if (a->getAABB().overlap(b->getAABB()) && Callback(a, b, &query)) return true;
    }
    return out->in_collision;
  }
};

namespace {

// The active joints, checked against the robot (in range, each once) and q_fixed (full, finite).
std::vector<int> ValidActiveJoints(std::vector<int> active, const VectorX& q_fixed, int nq) {
  if (q_fixed.size() != nq || !q_fixed.allFinite())
    Throw("FclCollisionChecker: q_fixed must hold {} finite values, it has {}", nq, q_fixed.size());
  std::vector<int> sorted = active;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (sorted[i] < 0 || sorted[i] >= nq) Throw("FclCollisionChecker: active joint index {} is not in [0, {})", sorted[i], nq);
    if (i > 0 && sorted[i] == sorted[i - 1]) Throw("FclCollisionChecker: active joint index {} appears twice", sorted[i]);
  }
  return active;
}

}  // namespace

FclCollisionChecker::FclCollisionChecker(const PlanningScene& scene, FclGeometry geometry)
    : FclCollisionChecker(scene, geometry, AllJoints(scene.collision_model().num_joints()),
                          VectorX::Zero(scene.collision_model().num_joints())) {}

FclCollisionChecker::FclCollisionChecker(const PlanningScene& scene, FclGeometry geometry, std::vector<int> active,
                                         const VectorX& q_fixed)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.model = scene.collision_model_ptr();
  I.geometry = geometry;
  I.obstacles = scene.obstacles();
  const RobotCollisionModel& m = *I.model;
  const CollisionModelParams& p = m.params();
  I.active = ValidActiveJoints(std::move(active), q_fixed, m.num_joints());
  const auto add_info = [&](const Impl::Info& info) {
    I.infos.push_back(info);
    return reinterpret_cast<void*>(I.infos.size() - 1);
  };
  double max_obstacle_pad = 0;
  for (const auto& o : I.obstacles) max_obstacle_pad = std::max(max_obstacle_pad, o.padding);
  // Robot.
  if (geometry == FclGeometry::kSpheres) {
    // Broadphase spheres grown by the largest offset any narrow phase uses.
    const double grow = std::max({p.link_padding + max_obstacle_pad, 2 * p.self_padding});
    I.exact_spheres.resize(m.spheres().size());
    for (std::size_t s = 0; s < m.spheres().size(); ++s) {
      const CollisionSphere& sp = m.spheres()[s];
      Impl::Info info;
      info.link = sp.link;
      info.body = sp.body;
      info.sphere = static_cast<int>(s);
      info.X_BG.p = sp.p_BS;
      auto obj = std::make_unique<Object>(std::make_shared<fcl::Sphered>(sp.radius + grow));
      obj->setUserData(add_info(info));
      I.robot_objects.push_back(std::move(obj));
    }
    // Exact static link primitives (self-collision only), as in the sphere checker.
    if (p.exact_static_links) {
      for (const StaticPrimitive& sp : m.static_primitives()) {
        Impl::Info info;
        info.link = sp.link;
        info.body = sp.body;
        info.is_static_primitive = true;
        info.X_BG = RigidTransform::FromPose(sp.shape.X_WO);
        auto obj = std::make_unique<Object>(MakeGeometry(sp.shape, 0.0));
        obj->setUserData(add_info(info));
        I.robot_objects.push_back(std::move(obj));
      }
    }
  } else {
    // Every link primitive, grown by the link padding (obstacles) and, in a twin, by the self padding.
    const auto& links = m.robot().links();
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      for (const Shape& shape : links[l].collision) {
        Impl::Info info;
        info.link = l;
        info.body = m.body_of_link(l);
        info.X_BG = m.X_BL(l) * RigidTransform::FromPose(shape.X_LS);
        auto obj = std::make_unique<Object>(MakeGeometry(shape.type, shape.size, p.link_padding, shape.mesh));
        obj->setUserData(add_info(info));
        I.robot_objects.push_back(std::move(obj));
        I.self_objects.resize(I.infos.size());
        I.self_objects.back() =
            std::make_unique<Object>(MakeGeometry(shape.type, shape.size, p.self_padding, shape.mesh));
      }
    }
  }
  // World.
  for (std::size_t i = 0; i < I.obstacles.size(); ++i) {
    const CollisionObject& o = I.obstacles[i];
    Impl::Info info;
    info.is_obstacle = true;
    info.obstacle = static_cast<int>(i);
    info.padding = o.padding;
    const double grow = geometry == FclGeometry::kLinkPrimitives ? o.padding : 0.0;
    auto obj = std::make_unique<Object>(MakeGeometry(o, grow));
    obj->setTransform(o.X_WO.linear(), o.X_WO.translation());
    obj->computeAABB();
    obj->setUserData(add_info(info));
    I.world_objects.push_back(std::move(obj));
  }
  I.Specialize(q_fixed);
}

FclCollisionChecker::~FclCollisionChecker() = default;

FclGeometry FclCollisionChecker::geometry() const { return impl_->geometry; }

bool FclCollisionChecker::IsFree(const VectorX& q) {
  CollisionReport report;
  return !impl_->Run(q, false, &report);
}

CollisionReport FclCollisionChecker::Check(const VectorX& q) {
  CollisionReport report;
  impl_->Run(q, true, &report);
  std::sort(report.contacts.begin(), report.contacts.end(),
            [](const CollisionContact& x, const CollisionContact& y) { return x.depth > y.depth; });
  return report;
}

}  // namespace vsrrt
