#include "ros/sim_server.h"

#include <chrono>
#include <cmath>
#include <thread>

#include <baxter_core_msgs/JointCommand.h>
#include <fmt/format.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <vsrrt_msgs/RobotContacts.h>
#include <vsrrt_msgs/ServoReference.h>

#include "ros/joint_command_check.h"
#include "ros/node_init.h"
#include "ros/ros_conversions.h"
#include "ros/ros_params.h"
#include "vsrrt/common/error.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/pipeline/simulated_robot.h"

namespace vsrrt::ros1 {
namespace {

using WallClock = std::chrono::steady_clock;

// A periodic event in simulated time: due once per period, never more often.
class Schedule {
 public:
  Schedule(double start, double rate_hz) : next_(start), period_(1.0 / rate_hz) {}
  bool Due(double t) {
    if (t + 1e-9 < next_) return false;
    next_ += period_;
    if (next_ <= t) next_ = t + period_;
    return true;
  }

 private:
  double next_, period_;
};

std_msgs::Header Header(const ros::Time& stamp, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame;
  return h;
}

geometry_msgs::PoseStamped Stamped(const Pose& X, const std_msgs::Header& header) {
  geometry_msgs::PoseStamped msg;
  msg.header = header;
  msg.pose = ToPoseMsg(X);
  return msg;
}

}  // namespace

SimServerOptions SimServerOptions::FromParams(const ros::NodeHandle& p) {
  SimServerOptions o;
  ReadParam(p, "joint_states_topic", &o.joint_states);
  ReadParam(p, "limbs", &o.limbs);
  ReadParam(p, "hand_camera", &o.hand_camera);
  ReadParam(p, "cloud_topic", &o.cloud);
  ReadParam(p, "rgb_camera", &o.rgb_camera);
  ReadParam(p, "depth_camera_info_topic", &o.depth_camera_info);
  ReadParam(p, "reference_topic", &o.reference);
  ReadParam(p, "ground_truth_ns", &o.truth_ns);
  ReadParam(p, "overview_topic", &o.overview);
  ReadParam(p, "world_frame", &o.world_frame);
  ReadParam(p, "pedestal_frame", &o.pedestal_frame);
  ReadParam(p, "joint_state_rate", &o.joint_state_rate);
  ReadParam(p, "hand_camera_rate", &o.hand_camera_rate);
  ReadParam(p, "pedestal_rate", &o.pedestal_rate);
  ReadParam(p, "overview_rate", &o.overview_rate);
  ReadParam(p, "clock_rate", &o.clock_rate);
  ReadParam(p, "real_time_factor", &o.real_time_factor);
  WithErrorContext("parameters of " + p.getNamespace(), [&] { o.Validate(); });
  return o;
}

void SimServerOptions::Validate() const {
  RequirePositive(joint_state_rate, "joint_state_rate");
  RequirePositive(hand_camera_rate, "hand_camera_rate");
  RequirePositive(pedestal_rate, "pedestal_rate");
  RequirePositive(overview_rate, "overview_rate");
  RequirePositive(clock_rate, "clock_rate");
  RequirePositive(real_time_factor, "real_time_factor");
  if (world_frame.empty() || pedestal_frame.empty()) Throw("~world_frame and ~pedestal_frame must not be empty");
}

nlohmann::json SimServerOptions::ToJson() const {
  return {{"joint_states_topic", joint_states}, {"limbs", limbs},
          {"hand_camera", hand_camera},         {"cloud_topic", cloud},
          {"rgb_camera", rgb_camera},           {"depth_camera_info_topic", depth_camera_info},
          {"reference_topic", reference},       {"ground_truth_ns", truth_ns},
          {"overview_topic", overview},         {"world_frame", world_frame},
          {"pedestal_frame", pedestal_frame},   {"joint_state_rate", joint_state_rate},
          {"hand_camera_rate", hand_camera_rate}, {"pedestal_rate", pedestal_rate},
          {"overview_rate", overview_rate},     {"clock_rate", clock_rate},
          {"real_time_factor", real_time_factor}};
}

struct SimServer::Impl {
  Simulator& sim;
  SimServerOptions options;
  ros::NodeHandle node;
  ros::CallbackQueue queue;  // the commands, applied between physics steps in Run's thread
  ros::Publisher clock_pub, joints_pub, image_pub, image_info_pub, cloud_pub, rgb_pub, rgb_info_pub, depth_info_pub,
      reference_pub, truth_pose_pub, contacts_pub, depth_pose_pub, reference_pose_pub, scene_pub, overview_pub;
  struct Limb {
    std::string topic;
    LimbJoints joints;
    ros::Subscriber subscriber;
  };
  std::vector<Limb> limbs;
  tf2_ros::StaticTransformBroadcaster static_tf;
  std::string hand_frame;
  int applied = 0, rejected = 0;

  Impl(Simulator& s, const SimServerOptions& o) : sim(s), options(o) { node.setCallbackQueue(&queue); }

  std::string Truth(const std::string& name) const { return options.truth_ns + "/" + name; }

  void OnCommand(std::size_t limb, const baxter_core_msgs::JointCommandConstPtr& msg) {
    const Limb& l = limbs[limb];
    std::string reason = CheckJointCommand(*msg, l.joints);
    if (reason.empty()) {
      std::map<std::string, double> q;
      for (std::size_t i = 0; i < msg->names.size(); ++i) q[msg->names[i]] = msg->command[i];
      try {
        sim.CommandJointPositions(q);
      } catch (const Error& e) {
        reason = e.what();
      }
    }
    if (!reason.empty()) {
      ++rejected;
      LogToRos(LogLevel::kError, fmt::format("{}: JointCommand rejected, not applied: {}", l.topic, reason));
      return;
    }
    ++applied;
  }

  // The limbs and the joints each may move (see SimServerOptions::limbs).
  void MakeLimbs() {
    const RobotModel& model = sim.nominal_robot();
    for (const std::string& side : options.limbs) {
      Limb limb{fmt::format("/robot/limb/{}/joint_command", side), {}, {}};
      for (int index : model.movable_joints()) {
        const Joint& j = model.joints()[index];
        if (j.name.rfind(side + "_", 0) == 0) limb.joints[j.name] = {j.lower, j.upper};
      }
      if (!limb.joints.empty()) limbs.push_back(std::move(limb));
    }
    if (limbs.empty()) {
      Limb limb{"/robot/limb/arm/joint_command", {}, {}};
      for (int index : model.movable_joints()) limb.joints[model.joints()[index].name] = {model.joints()[index].lower,
                                                                                          model.joints()[index].upper};
      limbs.push_back(std::move(limb));
    }
    for (std::size_t i = 0; i < limbs.size(); ++i) {
      const boost::function<void(const baxter_core_msgs::JointCommandConstPtr&)> callback =
          [this, i](const baxter_core_msgs::JointCommandConstPtr& msg) { OnCommand(i, msg); };
      limbs[i].subscriber = node.subscribe<baxter_core_msgs::JointCommand>(limbs[i].topic, 10, callback, ros::VoidConstPtr(),
                                                                           ros::TransportHints().tcpNoDelay());
    }
  }

  // The servo's reference as the in-process mission takes it, published latched with its truth.
  void PublishReference(const ServoSimulationParams& params) {
    SimulatedRobot robot(sim);
    ServoSimulationResult servo;
    GoalSolutions goal;
    robot.TakeServoReference(params, &servo, &goal);
    const ros::Time stamp(sim.time());
    const std_msgs::Header header = Header(stamp, hand_frame);
    vsrrt_msgs::ServoReference msg;
    msg.header = header;
    msg.image = ToImageMsg(servo.reference.image, header);
    if (!servo.reference.mask.empty()) msg.mask = ToImageMsg(servo.reference.mask, header);
    if (!servo.reference.depth.empty()) msg.depth = ToImageMsg(servo.reference.depth, header);
    msg.camera_info = ToCameraInfo(servo.reference.intrinsics, header);
    msg.joint_state.header = header;
    msg.joint_state.name = servo.arm_joints;
    msg.joint_state.position.assign(servo.q_reference.data(), servo.q_reference.data() + servo.q_reference.size());
    reference_pub.publish(msg);
    reference_pose_pub.publish(Stamped(servo.X_reference, Header(stamp, options.world_frame)));
  }

  void Advertise() {
    const std::string& h = options.hand_camera;
    clock_pub = node.advertise<rosgraph_msgs::Clock>("/clock", 10);
    joints_pub = node.advertise<sensor_msgs::JointState>(options.joint_states, 10);
    image_pub = node.advertise<sensor_msgs::Image>(h + "/image", 2);
    image_info_pub = node.advertise<sensor_msgs::CameraInfo>(h + "/camera_info", 2);
    cloud_pub = node.advertise<sensor_msgs::PointCloud2>(options.cloud, 1);
    rgb_pub = node.advertise<sensor_msgs::Image>(options.rgb_camera + "/image_raw", 1);
    rgb_info_pub = node.advertise<sensor_msgs::CameraInfo>(options.rgb_camera + "/camera_info", 1);
    depth_info_pub = node.advertise<sensor_msgs::CameraInfo>(options.depth_camera_info, 1);
    reference_pub = node.advertise<vsrrt_msgs::ServoReference>(options.reference, 1, /*latch=*/true);
    truth_pose_pub = node.advertise<geometry_msgs::PoseStamped>(Truth("hand_camera_pose"), 50);
    contacts_pub = node.advertise<vsrrt_msgs::RobotContacts>(Truth("contacts"), 10);
    depth_pose_pub = node.advertise<geometry_msgs::PoseStamped>(Truth("depth_camera_pose"), 1, true);
    reference_pose_pub = node.advertise<geometry_msgs::PoseStamped>(Truth("reference_camera_pose"), 1, true);
    scene_pub = node.advertise<visualization_msgs::MarkerArray>(Truth("pedestal_scene"), 4);
    overview_pub = node.advertise<sensor_msgs::Image>(options.overview, 1, true);
  }

  // The pedestal camera's calibrated pose on tf (what the robot believes), its true pose on the truth topic.
  void PublishCameraPoses() {
    geometry_msgs::TransformStamped t;
    t.header = Header(ros::Time(sim.time()), options.world_frame);
    t.child_frame_id = options.pedestal_frame;
    t.transform = ToTransformMsg(sim.ReportedCameraPose(SimCamera::kDepth));
    static_tf.sendTransform(t);
    depth_pose_pub.publish(Stamped(sim.TrueCameraPose(SimCamera::kDepth), Header(ros::Time(sim.time()), options.world_frame)));
  }

  void PublishJoints(const ros::Time& stamp) {
    sensor_msgs::JointState msg;
    msg.header = Header(stamp, "");
    msg.name = sim.joint_names();
    const VectorX q = sim.JointPositions(), v = sim.JointVelocities();
    msg.position.assign(q.data(), q.data() + q.size());
    msg.velocity.assign(v.data(), v.data() + v.size());
    joints_pub.publish(msg);
    truth_pose_pub.publish(Stamped(sim.TrueEndEffectorPose(), Header(stamp, options.world_frame)));
    contacts_pub.publish(ToContactsMsg(sim.collision_monitor(), Header(stamp, options.world_frame)));
  }

  void PublishHandCamera(const ros::Time& stamp) {
    const std_msgs::Header header = Header(stamp, hand_frame);
    image_pub.publish(ToImageMsg(sim.RenderRgb(SimCamera::kWrist), header));
    image_info_pub.publish(ToCameraInfo(sim.Intrinsics(SimCamera::kWrist), header));
    truth_pose_pub.publish(Stamped(sim.TrueEndEffectorPose(), Header(stamp, options.world_frame)));
  }

  // The organized cloud in the camera's optical frame, as openni publishes it, with the truth scene.
  void PublishPedestal(const ros::Time& stamp) {
    const std_msgs::Header header = Header(stamp, options.pedestal_frame);
    const RgbdImage view = sim.RenderRgbd(SimCamera::kDepth);
    const CameraIntrinsics& K = sim.Intrinsics(SimCamera::kDepth);
    cloud_pub.publish(ToPointCloud2(PointCloudFromDepth(view.depth, K, Pose::Identity(), &view.rgb), header));
    rgb_pub.publish(ToImageMsg(view.rgb, header));
    rgb_info_pub.publish(ToCameraInfo(K, header));
    depth_info_pub.publish(ToCameraInfo(K, header));
    scene_pub.publish(TruthSceneMarkers(SimulationTruthScene(sim), Header(stamp, options.world_frame)));
  }
};

SimServer::SimServer(Simulator& sim, const ServoSimulationParams& reference_params, const SimServerOptions& options)
    : impl_(std::make_unique<Impl>(sim, options)) {
  options.Validate();
  Impl& s = *impl_;
  s.hand_frame = sim.scene().robot.arm_chain_tip;
  s.Advertise();
  s.MakeLimbs();
  s.PublishReference(reference_params);
  s.PublishCameraPoses();
}

SimServer::~SimServer() = default;

int SimServer::commands_applied() const { return impl_->applied; }
int SimServer::commands_rejected() const { return impl_->rejected; }

void SimServer::Run() {
  Impl& s = *impl_;
  const SimServerOptions& o = s.options;
  const double t0 = s.sim.time();
  Schedule joints(t0, o.joint_state_rate), hand(t0, o.hand_camera_rate), pedestal(t0, o.pedestal_rate),
      overview(t0, o.overview_rate), clock(t0, o.clock_rate);
  auto wall0 = WallClock::now();
  const auto lag_limit = std::chrono::milliseconds(100);
  while (ros::ok()) {
    s.queue.callAvailable();
    const double t = s.sim.time();
    const ros::Time stamp(t);
    if (clock.Due(t)) {
      rosgraph_msgs::Clock msg;
      msg.clock = stamp;
      s.clock_pub.publish(msg);
    }
    if (joints.Due(t)) s.PublishJoints(stamp);
    if (hand.Due(t) && (s.image_pub.getNumSubscribers() > 0 || s.image_info_pub.getNumSubscribers() > 0))
      s.PublishHandCamera(stamp);
    if (pedestal.Due(t) && (s.cloud_pub.getNumSubscribers() > 0 || s.rgb_pub.getNumSubscribers() > 0))
      s.PublishPedestal(stamp);
    if (overview.Due(t) && s.overview_pub.getNumSubscribers() > 0)
      s.overview_pub.publish(ToImageMsg(s.sim.RenderOverview(), Header(stamp, o.world_frame)));
    s.sim.Step(1);
    // Pace: simulated time runs at real_time_factor x the wall clock, or slower when it cannot keep up.
    const auto target = wall0 + std::chrono::duration_cast<WallClock::duration>(
                                    std::chrono::duration<double>((s.sim.time() - t0) / o.real_time_factor));
    const auto now = WallClock::now();
    if (target > now)
      std::this_thread::sleep_until(target);
    else if (now - target > lag_limit)
      wall0 += now - target - lag_limit;
  }
}

}  // namespace vsrrt::ros1
