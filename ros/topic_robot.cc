#include "ros/topic_robot.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include <baxter_core_msgs/JointCommand.h>
#include <fmt/format.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <vsrrt_msgs/RobotContacts.h>
#include <vsrrt_msgs/ServoReference.h>

#include "ros/ros_conversions.h"
#include "ros/ros_params.h"
#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/pipeline/servo_simulation.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/servo/servo_reference.h"

namespace vsrrt::ros1 {
namespace {

using WallClock = std::chrono::steady_clock;

}  // namespace

TopicRobotOptions TopicRobotOptions::FromParams(const ros::NodeHandle& p) {
  TopicRobotOptions o;
  ReadParam(p, "joint_states_topic", &o.joint_states);
  ReadParam(p, "joint_command_topic", &o.joint_command);
  ReadParam(p, "hand_camera_image_topic", &o.hand_camera_image);
  ReadParam(p, "hand_camera_info_topic", &o.hand_camera_info);
  ReadParam(p, "cloud_topic", &o.cloud);
  ReadParam(p, "cloud_camera_info_topic", &o.cloud_camera_info);
  ReadParam(p, "world_frame", &o.world_frame);
  ReadParam(p, "reference_topic", &o.reference);
  ReadParam(p, "reference_dir", &o.reference_dir);
  ReadParam(p, "goal_topic", &o.goal);
  ReadParam(p, "ground_truth_ns", &o.truth_ns);
  ReadParam(p, "overview_topic", &o.overview);
  ReadParam(p, "command_rate", &o.command_rate_hz);
  ReadParam(p, "max_image_age", &o.max_image_age);
  ReadParam(p, "camera_timeout", &o.camera_timeout);
  ReadParam(p, "topic_timeout", &o.topic_timeout);
  ReadParam(p, "settle_position_tolerance", &o.settle_position_tolerance);
  ReadParam(p, "settle_velocity_tolerance", &o.settle_velocity_tolerance);
  WithErrorContext("parameters of " + p.getNamespace(), [&] { o.Validate(); });
  return o;
}

void TopicRobotOptions::Validate() const {
  RequirePositive(command_rate_hz, "command_rate");
  RequirePositive(max_image_age, "max_image_age");
  RequirePositive(camera_timeout, "camera_timeout");
  RequirePositive(topic_timeout, "topic_timeout");
  RequirePositive(settle_position_tolerance, "settle_position_tolerance");
  RequirePositive(settle_velocity_tolerance, "settle_velocity_tolerance");
  for (const auto& [name, topic] : {std::pair{"joint_states_topic", &joint_states}, {"joint_command_topic", &joint_command},
                                    {"hand_camera_image_topic", &hand_camera_image}, {"cloud_topic", &cloud},
                                    {"world_frame", &world_frame}})
    if (topic->empty()) Throw("~{} is empty", name);
}

nlohmann::json TopicRobotOptions::ToJson() const {
  return {{"joint_states_topic", joint_states},
          {"joint_command_topic", joint_command},
          {"hand_camera_image_topic", hand_camera_image},
          {"hand_camera_info_topic", hand_camera_info},
          {"cloud_topic", cloud},
          {"cloud_camera_info_topic", cloud_camera_info},
          {"world_frame", world_frame},
          {"reference_topic", reference},
          {"reference_dir", reference_dir},
          {"goal_topic", goal},
          {"ground_truth_ns", truth_ns},
          {"overview_topic", overview},
          {"ground_truth", ground_truth},
          {"goal_from_topic", goal_from_topic},
          {"command_rate", command_rate_hz},
          {"max_image_age", max_image_age},
          {"camera_timeout", camera_timeout},
          {"topic_timeout", topic_timeout},
          {"settle_position_tolerance", settle_position_tolerance},
          {"settle_velocity_tolerance", settle_velocity_tolerance}};
}

struct TopicRobot::State {
  State(std::shared_ptr<const RobotModel> m, ArmTask t, const TopicRobotOptions& o)
      : model(std::move(m)), task(std::move(t)), options(o), chain(*model, task.base_link, task.camera_link) {}

  // ---- set-up (the mission thread) -----------------------------------------------------------
  std::shared_ptr<const RobotModel> model;
  ArmTask task;
  TopicRobotOptions options;
  KinematicChain chain;
  std::vector<std::string> joint_names;  // the model's movable joints
  ros::NodeHandle node;
  ros::CallbackQueue queue;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  tf2_ros::Buffer tf{ros::Duration(60)};
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;
  ros::Publisher command_pub;
  ros::Subscriber joints_sub, image_sub, image_info_sub, cloud_sub, cloud_info_sub, reference_sub, goal_sub,
      truth_pose_sub, contacts_sub, depth_pose_sub, scene_sub, reference_pose_sub, overview_sub;

  // ---- what the callbacks fill (under `mutex`) -----------------------------------------------
  struct JointSample {
    ros::Time stamp;
    VectorX q, v;
  };
  mutable std::mutex mutex;
  std::condition_variable changed;
  std::deque<JointSample> joints;
  std::string joints_error;
  sensor_msgs::ImageConstPtr image;                   // the newest wrist image
  std::deque<sensor_msgs::ImageConstPtr> image_queue;  // wrist images not yet taken, oldest first
  long images_dropped = 0;                             // pushed out of a full image_queue
  sensor_msgs::CameraInfoConstPtr image_info, cloud_info;
  sensor_msgs::PointCloud2ConstPtr cloud;
  vsrrt_msgs::ServoReferenceConstPtr reference;
  geometry_msgs::PoseStampedConstPtr goal, depth_pose_truth, reference_pose_truth;
  std::deque<std::pair<ros::Time, Pose>> truth_poses;
  vsrrt_msgs::RobotContactsConstPtr contacts;
  std::deque<visualization_msgs::MarkerArrayConstPtr> scenes;
  sensor_msgs::ImageConstPtr overview;
  long joint_states_received = 0, images_received = 0, clouds_received = 0;

  // ---- the mission thread's own --------------------------------------------------------------
  std::optional<VectorX> commanded;
  ros::Time last_command_stamp;
  ros::Time last_cloud_stamp;  // of the last cloud a capture returned: the next capture takes a newer one
  ros::Time next_tick;
  double command_period = 0.01;
  bool stream_active = false;
  ros::Time stream_start, last_image_stamp;
  long images_dropped_at_start = 0;
  vsrrt_msgs::RobotContacts contacts_baseline;
  long commands_sent = 0, servo_commands = 0, images_used = 0, images_stale = 0, images_skipped = 0;
  WallClock::time_point first_image_wall, last_image_wall;

  // ---- callbacks ------------------------------------------------------------------------------
  template <typename Ptr>
  void Store(Ptr* slot, const Ptr& msg, long* count = nullptr) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      *slot = msg;
      if (count) ++*count;
    }
    changed.notify_all();
  }
  void OnJoints(const sensor_msgs::JointStateConstPtr& msg) {
    JointSample s;
    std::string error;
    try {
      s.q = JointPositionsFromState(*msg, joint_names, options.joint_states);
      s.v = JointVelocitiesFromState(*msg, joint_names, options.joint_states);
    } catch (const Error& e) {
      error = e.what();
    }
    s.stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++joint_states_received;
      joints_error = error;
      if (error.empty()) {
        joints.push_back(std::move(s));
        while (joints.size() > 2 && (joints.back().stamp - joints.front().stamp).toSec() > 5) joints.pop_front();
      }
    }
    changed.notify_all();
  }
  // Every image is queued so that a burst (two arriving while the servo computes) is served in order, one
  // command each, rather than the older one passed over; the queue holds kImageQueue images.
  static constexpr std::size_t kImageQueue = 4;
  void OnImage(const sensor_msgs::ImageConstPtr& msg) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      image = msg;
      ++images_received;
      image_queue.push_back(msg);
      if (image_queue.size() > kImageQueue) {
        image_queue.pop_front();
        ++images_dropped;
      }
    }
    changed.notify_all();
  }
  void OnImageInfo(const sensor_msgs::CameraInfoConstPtr& msg) { Store(&image_info, msg); }
  void OnCloud(const sensor_msgs::PointCloud2ConstPtr& msg) { Store(&cloud, msg, &clouds_received); }
  void OnCloudInfo(const sensor_msgs::CameraInfoConstPtr& msg) { Store(&cloud_info, msg); }
  void OnReference(const vsrrt_msgs::ServoReferenceConstPtr& msg) { Store(&reference, msg); }
  void OnGoal(const geometry_msgs::PoseStampedConstPtr& msg) { Store(&goal, msg); }
  void OnDepthPose(const geometry_msgs::PoseStampedConstPtr& msg) { Store(&depth_pose_truth, msg); }
  void OnReferencePose(const geometry_msgs::PoseStampedConstPtr& msg) { Store(&reference_pose_truth, msg); }
  void OnContacts(const vsrrt_msgs::RobotContactsConstPtr& msg) { Store(&contacts, msg); }
  void OnOverview(const sensor_msgs::ImageConstPtr& msg) { Store(&overview, msg); }
  void OnTruthPose(const geometry_msgs::PoseStampedConstPtr& msg) {
    Pose X;
    try {
      X = FromPoseMsg(msg->pose, "truth pose");
    } catch (const Error&) {
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      truth_poses.emplace_back(msg->header.stamp, X);
      while (truth_poses.size() > 1000) truth_poses.pop_front();
    }
    changed.notify_all();
  }
  void OnScene(const visualization_msgs::MarkerArrayConstPtr& msg) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      scenes.push_back(msg);
      while (scenes.size() > 8) scenes.pop_front();
    }
    changed.notify_all();
  }

  // ---- helpers (the mission thread) ----------------------------------------------------------
  ros::TransportHints Hints() const { return ros::TransportHints().tcpNoDelay(); }
  std::string Truth(const std::string& name) const { return options.truth_ns + "/" + name; }

  void SubscribeImages() {
    if (image_sub) return;
    image_sub = node.subscribe(options.hand_camera_image, kImageQueue, &State::OnImage, this, Hints());
    if (!options.hand_camera_info.empty())
      image_info_sub = node.subscribe(options.hand_camera_info, 2, &State::OnImageInfo, this, Hints());
  }
  void UnsubscribeImages() {
    image_sub.shutdown();
    image_info_sub.shutdown();
  }
  void SubscribeCloud() {
    if (cloud_sub) return;
    cloud_sub = node.subscribe(options.cloud, 1, &State::OnCloud, this, Hints());
    if (!options.cloud_camera_info.empty())
      cloud_info_sub = node.subscribe(options.cloud_camera_info, 1, &State::OnCloudInfo, this, Hints());
    if (options.ground_truth) scene_sub = node.subscribe(Truth("pedestal_scene"), 4, &State::OnScene, this, Hints());
  }
  void UnsubscribeCloud() {
    cloud_sub.shutdown();
    cloud_info_sub.shutdown();
    scene_sub.shutdown();
  }

  // Waits (wall clock) until ready() or the deadline; the lock is held when ready() is called.
  template <typename Ready>
  bool WaitUntil(std::unique_lock<std::mutex>& lock, WallClock::time_point deadline, Ready ready) {
    while (!ready()) {
      if (!ros::ok() || WallClock::now() >= deadline) return ready();
      changed.wait_until(lock, std::min(deadline, WallClock::now() + std::chrono::milliseconds(20)));
    }
    return true;
  }
  template <typename Ready>
  bool WaitFor(std::unique_lock<std::mutex>& lock, double seconds, Ready ready) {
    return WaitUntil(lock, WallClock::now() + std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(seconds)), ready);
  }

  const JointSample& LatestJoints() const {
    if (joints.empty()) Throw("no joint state on {} yet", options.joint_states);
    return joints.back();
  }
  // The joint state at `stamp`: the last one at or before it, else the first after it.
  VectorX JointsAt(const ros::Time& stamp) const {
    if (joints.empty()) Throw("no joint state on {} yet", options.joint_states);
    const JointSample* best = &joints.front();
    for (const JointSample& s : joints)
      if (s.stamp <= stamp) best = &s;
    return best->q;
  }
  // The truth pose stamped closest to `stamp` within 11 ms (one joint-state period), waiting for it.
  std::optional<Pose> TruthPoseAt(std::unique_lock<std::mutex>& lock, const ros::Time& stamp) {
    WaitFor(lock, 0.5, [&] { return !truth_poses.empty() && truth_poses.back().first >= stamp; });
    std::optional<Pose> best;
    double best_dt = 0.011;
    for (const auto& [t, X] : truth_poses) {
      const double dt = std::abs((t - stamp).toSec());
      if (dt <= best_dt) {
        best_dt = dt;
        best = X;
      }
    }
    return best;
  }
  // Sleeps until ROS time `t`; a clock that stops for camera_timeout (wall) is an error.
  void SleepUntil(const ros::Time& t) {
    ros::Time last = ros::Time::now();
    auto still_since = WallClock::now();
    for (ros::Time now = last; now < t; now = ros::Time::now()) {
      if (!ros::ok()) Throw("ROS shut down while waiting for robot time {:.3f} s", t.toSec());
      if (now != last) {
        last = now;
        still_since = WallClock::now();
      } else if (SecondsSince(still_since) > options.camera_timeout) {
        Throw("the robot's clock stopped at {:.3f} s for {} s (is /clock published?)", now.toSec(), options.camera_timeout);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  void Publish(const VectorX& q) {
    if (std::size_t(q.size()) != joint_names.size())
      Throw("CommandJointPositions: {} positions for {} joints", q.size(), joint_names.size());
    baxter_core_msgs::JointCommand msg;
    msg.mode = baxter_core_msgs::JointCommand::POSITION_MODE;
    for (int i = 0; i < chain.num_joints(); ++i) {
      const int j = chain.movable_indices()[i];
      msg.names.push_back(joint_names[j]);
      msg.command.push_back(q[j]);
    }
    command_pub.publish(msg);
    commanded = q;
    last_command_stamp = ros::Time::now();
    ++commands_sent;
    if (stream_active) ++servo_commands;
  }
  double ChainError(const VectorX& q, const VectorX& target) const {
    double e = 0;
    for (int i = 0; i < chain.num_joints(); ++i) {
      const int j = chain.movable_indices()[i];
      e = std::max(e, std::abs(q[j] - target[j]));
    }
    return e;
  }
  double ChainSpeed(const VectorX& v) const {
    double s = 0;
    for (int i = 0; i < chain.num_joints(); ++i) s = std::max(s, std::abs(v[chain.movable_indices()[i]]));
    return s;
  }
  // The newest contacts message stamped at or after `stamp`.
  vsrrt_msgs::RobotContacts ContactsAfter(std::unique_lock<std::mutex>& lock, const ros::Time& stamp) {
    if (!WaitFor(lock, options.topic_timeout, [&] { return contacts && contacts->header.stamp >= stamp; }))
      Throw("no contact ground truth on {} after {:.3f} s", Truth("contacts"), stamp.toSec());
    return *contacts;
  }
};

TopicRobot::TopicRobot(std::shared_ptr<const RobotModel> nominal, ArmTask task, const TopicRobotOptions& options) {
  options.Validate();
  state_ = std::make_unique<State>(std::move(nominal), std::move(task), options);
  State& s = *state_;
  s.joint_names = s.model->movable_joint_names();
  s.node.setCallbackQueue(&s.queue);
  s.spinner = std::make_unique<ros::AsyncSpinner>(2, &s.queue);
  s.spinner->start();
  s.tf_listener = std::make_unique<tf2_ros::TransformListener>(s.tf);
  s.command_pub = s.node.advertise<baxter_core_msgs::JointCommand>(options.joint_command, 10);
  s.joints_sub = s.node.subscribe(options.joint_states, 50, &State::OnJoints, &s, s.Hints());
  if (options.reference_dir.empty())
    s.reference_sub = s.node.subscribe(options.reference, 1, &State::OnReference, &s, s.Hints());
  if (options.goal_from_topic) s.goal_sub = s.node.subscribe(options.goal, 1, &State::OnGoal, &s, s.Hints());
  if (options.ground_truth) {
    s.truth_pose_sub = s.node.subscribe(s.Truth("hand_camera_pose"), 200, &State::OnTruthPose, &s, s.Hints());
    s.contacts_sub = s.node.subscribe(s.Truth("contacts"), 10, &State::OnContacts, &s, s.Hints());
    s.depth_pose_sub = s.node.subscribe(s.Truth("depth_camera_pose"), 1, &State::OnDepthPose, &s, s.Hints());
    s.reference_pose_sub = s.node.subscribe(s.Truth("reference_camera_pose"), 1, &State::OnReferencePose, &s, s.Hints());
    if (!options.overview.empty()) s.overview_sub = s.node.subscribe(options.overview, 1, &State::OnOverview, &s, s.Hints());
  }
  // The cameras too, now: roscpp takes 0.1-0.2 s to connect a subscription, which is then spent while
  // the robot starts rather than after it (WaitForTopics unsubscribes them once they have spoken).
  s.SubscribeImages();
  s.SubscribeCloud();
}

TopicRobot::~TopicRobot() {
  if (state_ && state_->spinner) state_->spinner->stop();
}

std::string TopicRobot::WaitForTopics() {
  State& s = *state_;
  const TopicRobotOptions& o = s.options;
  const auto deadline =
      WallClock::now() + std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(o.topic_timeout));
  std::vector<std::string> missing;
  const auto within = fmt::format("within {} s", o.topic_timeout);
  // Under use_sim_time nothing moves before /clock does.
  if (ros::Time::isSimTime()) {
    while (ros::Time::now().isZero() && WallClock::now() < deadline && ros::ok())
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (ros::Time::now().isZero()) return fmt::format("no message on /clock {} (use_sim_time is set)", within);
  }
  s.SubscribeImages();
  s.SubscribeCloud();
  std::unique_lock<std::mutex> lock(s.mutex);
  const auto need = [&](const std::string& what, auto ready) {
    if (!s.WaitUntil(lock, deadline, ready)) missing.push_back(what);
  };
  need(fmt::format("no message on {} {}", o.joint_states, within), [&] { return s.joint_states_received > 0; });
  if (s.joints.empty() && !s.joints_error.empty()) missing.back() = s.joints_error;
  need(fmt::format("no message on {} {}", o.hand_camera_image, within), [&] { return s.image != nullptr; });
  if (!o.hand_camera_info.empty())
    need(fmt::format("no message on {} {}", o.hand_camera_info, within), [&] { return s.image_info != nullptr; });
  need(fmt::format("no message on {} {}", o.cloud, within), [&] { return s.cloud != nullptr; });
  if (!o.cloud_camera_info.empty())
    need(fmt::format("no message on {} {}", o.cloud_camera_info, within), [&] { return s.cloud_info != nullptr; });
  if (o.reference_dir.empty())
    need(fmt::format("no message on {} {}", o.reference, within), [&] { return s.reference != nullptr; });
  if (o.goal_from_topic) need(fmt::format("no message on {} {}", o.goal, within), [&] { return s.goal != nullptr; });
  if (o.ground_truth) {
    need(fmt::format("no message on {} {}", s.Truth("hand_camera_pose"), within), [&] { return !s.truth_poses.empty(); });
    need(fmt::format("no message on {} {}", s.Truth("contacts"), within), [&] { return s.contacts != nullptr; });
    need(fmt::format("no message on {} {}", s.Truth("depth_camera_pose"), within), [&] { return s.depth_pose_truth != nullptr; });
    need(fmt::format("no message on {} {}", s.Truth("reference_camera_pose"), within),
         [&] { return s.reference_pose_truth != nullptr; });
  }
  // The cloud's pose on tf.
  if (s.cloud) {
    const std::string frame = s.cloud->header.frame_id;
    lock.unlock();
    std::string error;
    while (!s.tf.canTransform(o.world_frame, frame, ros::Time(0), &error) && WallClock::now() < deadline && ros::ok())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!s.tf.canTransform(o.world_frame, frame, ros::Time(0), &error))
      missing.push_back(fmt::format("no transform {} <- {} on tf {}: {}", o.world_frame, frame, within, error));
    lock.lock();
  }
  // The goal, in the world frame.
  if (o.goal_from_topic && s.goal) {
    const geometry_msgs::PoseStamped goal = *s.goal;
    lock.unlock();
    try {
      Pose X_FG = FromPoseMsg(goal.pose, o.goal);
      if (!goal.header.frame_id.empty() && goal.header.frame_id != o.world_frame)
        X_FG = FromTransformMsg(s.tf.lookupTransform(o.world_frame, goal.header.frame_id, ros::Time(0),
                                                     ros::Duration(o.topic_timeout)).transform, "tf") * X_FG;
      s.task.goal_X_WC = X_FG;
    } catch (const std::exception& e) {
      missing.push_back(fmt::format("{}: the goal's frame '{}': {}", o.goal, goal.header.frame_id, e.what()));
    }
    lock.lock();
  }
  lock.unlock();
  // The cameras are subscribed again when they are needed (the simulator renders only for subscribers).
  s.UnsubscribeImages();
  s.UnsubscribeCloud();
  std::string out;
  for (const std::string& m : missing) out += (out.empty() ? "" : "; ") + m;
  return out;
}

nlohmann::json TopicRobot::StatsJson() const {
  const State& s = *state_;
  std::lock_guard<std::mutex> lock(s.mutex);
  const double servo_wall = std::chrono::duration<double>(s.last_image_wall - s.first_image_wall).count();
  return {{"joint_states_received", s.joint_states_received},
          {"wrist_images_received", s.images_received},
          {"wrist_images_used", s.images_used},
          {"wrist_images_stale", s.images_stale},
          {"wrist_images_skipped", s.images_skipped},
          {"clouds_received", s.clouds_received},
          {"commands_sent", s.commands_sent},
          {"servo_commands_sent", s.servo_commands},
          {"servo_image_rate_hz", s.images_used > 1 && servo_wall > 0 ? nlohmann::json((s.images_used - 1) / servo_wall)
                                                                      : nlohmann::json(nullptr)},
          {"sim_time", ros::Time::isSimTime()},
          {"options", s.options.ToJson()}};
}

const RobotModel& TopicRobot::nominal_robot() const { return *state_->model; }
const ArmTask& TopicRobot::task() const { return state_->task; }
double TopicRobot::time() { return ros::Time::now().toSec(); }

VectorX TopicRobot::JointPositions() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->LatestJoints().q;
}

VectorX TopicRobot::CommandedJointPositions() {
  if (state_->commanded) return *state_->commanded;
  return JointPositions();
}

void TopicRobot::CommandJointPositions(const VectorX& q) { state_->Publish(q); }

double TopicRobot::TrackingError() {
  State& s = *state_;
  if (!s.commanded) return 0;
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.ChainError(s.LatestJoints().q, *s.commanded);
}

double TopicRobot::CommandPeriod(double /*rate_hz*/) {
  state_->command_period = 1.0 / state_->options.command_rate_hz;
  state_->next_tick = ros::Time::now();
  return state_->command_period;
}

void TopicRobot::WaitCommandPeriod(double period) {
  State& s = *state_;
  s.next_tick += ros::Duration(period);
  const ros::Time now = ros::Time::now();
  if (now > s.next_tick + ros::Duration(period)) s.next_tick = now;  // fell behind: no burst of commands
  s.SleepUntil(s.next_tick);
}

bool TopicRobot::SettleAt(const VectorX& q, double max_time, double* elapsed) {
  State& s = *state_;
  s.stream_active = false;
  // The servo comes after a settle: its camera's connection (0.1-0.2 s in roscpp) is made meanwhile.
  s.SubscribeImages();
  const double period = CommandPeriod(s.options.command_rate_hz);
  const ros::Time start = ros::Time::now();
  bool settled = false;
  for (;;) {
    s.Publish(q);
    {
      std::unique_lock<std::mutex> lock(s.mutex);
      const State::JointSample& j = s.LatestJoints();
      settled = j.stamp >= start && s.ChainError(j.q, q) < s.options.settle_position_tolerance &&
                s.ChainSpeed(j.v) < s.options.settle_velocity_tolerance;
    }
    if (settled || (ros::Time::now() - start).toSec() >= max_time) break;
    WaitCommandPeriod(period);
  }
  if (elapsed) *elapsed = (ros::Time::now() - start).toSec();
  return settled;
}

PedestalFrame TopicRobot::CapturePedestalFrame() {
  State& s = *state_;
  const TopicRobotOptions& o = s.options;
  const auto t0 = WallClock::now();
  std::unique_lock<std::mutex> lock(s.mutex);
  // A cloud taken after the last command (the arm where the encoders say), and not one a capture already
  // returned (a retry after a lost frame, or the frames perception averages, each want a new one).
  const ros::Time since = s.last_command_stamp;
  // The truth scene of a cloud comes right after it; the first cloud after subscribing may come without
  // one (the scene's subscription was not connected yet): then the next cloud is taken.
  const auto scene_of = [&](const sensor_msgs::PointCloud2ConstPtr& cloud) -> visualization_msgs::MarkerArrayConstPtr {
    for (const auto& m : s.scenes)
      if (!m->markers.empty() && m->markers.front().header.stamp == cloud->header.stamp) return m;
    return nullptr;
  };
  const auto fresh = [&] {
    return s.cloud && s.cloud->header.stamp >= since &&
           (s.last_cloud_stamp.isZero() || s.cloud->header.stamp > s.last_cloud_stamp);
  };
  const auto ready = [&] { return fresh() && (!o.ground_truth || scene_of(s.cloud) != nullptr); };
  if (!ready()) {
    lock.unlock();
    s.SubscribeCloud();
    lock.lock();
    if (!s.WaitFor(lock, o.topic_timeout, ready)) {
      if (!fresh())
        Throw("no cloud on {} stamped after {:.3f} s within {} s", o.cloud, std::max(since, s.last_cloud_stamp).toSec(),
              o.topic_timeout);
      Throw("no truth scene on {} for the clouds within {} s", s.Truth("pedestal_scene"), o.topic_timeout);
    }
  }
  const sensor_msgs::PointCloud2ConstPtr cloud = s.cloud;
  s.last_cloud_stamp = cloud->header.stamp;
  const sensor_msgs::CameraInfoConstPtr info = s.cloud_info;
  VectorX q = s.JointsAt(cloud->header.stamp);
  std::optional<PedestalTruth> truth;
  if (o.ground_truth) {
    if (!s.depth_pose_truth) Throw("no truth on {}", s.Truth("depth_camera_pose"));
    truth = PedestalTruth{FromPoseMsg(s.depth_pose_truth->pose, s.Truth("depth_camera_pose")),
                          TruthSceneFromMarkers(*scene_of(cloud))};
  }
  lock.unlock();
  s.UnsubscribeCloud();

  if (!info) Throw("no camera info on {}", o.cloud_camera_info);
  Pose X_WC;
  try {
    X_WC = FromTransformMsg(
        s.tf.lookupTransform(o.world_frame, cloud->header.frame_id, ros::Time(0), ros::Duration(o.topic_timeout)).transform,
        "tf " + o.world_frame + " <- " + cloud->header.frame_id);
  } catch (const tf2::TransformException& e) {
    Throw("{}: no pose of frame '{}' in '{}' on tf: {}", o.cloud, cloud->header.frame_id, o.world_frame, e.what());
  }
  PedestalFrame f = ToPedestalFrame(*cloud, FromCameraInfo(*info, o.cloud_camera_info), X_WC, std::move(q), o.cloud);
  f.truth = std::move(truth);
  f.capture_ms = 1e3 * SecondsSince(t0);
  return f;
}

WristStream TopicRobot::StartWristImages(double period) {
  State& s = *state_;
  s.SubscribeImages();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.stream_active = true;
  s.stream_start = ros::Time::now();
  s.last_image_stamp = ros::Time();
  s.image_queue.clear();
  s.images_dropped_at_start = s.images_dropped;
  s.images_used = s.images_stale = s.images_skipped = s.servo_commands = 0;
  return {period, 0};
}

std::optional<WristImage> TopicRobot::NextWristImage() {
  State& s = *state_;
  const TopicRobotOptions& o = s.options;
  std::unique_lock<std::mutex> lock(s.mutex);
  // The oldest queued image after the last one used that is fresh enough; stale ones are counted and
  // passed over, so images are used in order and none twice.
  const auto usable = [&] {
    while (!s.image_queue.empty()) {
      const ros::Time stamp = s.image_queue.front()->header.stamp;
      if (stamp <= s.last_image_stamp || stamp < s.stream_start) {
        s.image_queue.pop_front();
      } else if ((ros::Time::now() - stamp).toSec() > o.max_image_age) {
        s.image_queue.pop_front();
        ++s.images_stale;
      } else {
        return true;
      }
    }
    return false;
  };
  if (!s.WaitFor(lock, o.camera_timeout, usable)) return std::nullopt;
  const sensor_msgs::ImageConstPtr msg = s.image_queue.front();
  s.image_queue.pop_front();
  s.images_skipped = s.images_dropped - s.images_dropped_at_start;
  s.last_image_stamp = msg->header.stamp;
  s.last_image_wall = WallClock::now();
  if (s.images_used++ == 0) s.first_image_wall = s.last_image_wall;
  WristImage w;
  w.q = s.JointsAt(msg->header.stamp);
  w.time = msg->header.stamp.toSec();
  if (o.ground_truth) w.X_true = s.TruthPoseAt(lock, msg->header.stamp);
  lock.unlock();
  w.image = RgbFromImageMsg(*msg, o.hand_camera_image);
  return w;
}

CameraIntrinsics TopicRobot::WristIntrinsics() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  if (!state_->image_info) Throw("no camera info on {}", state_->options.hand_camera_info);
  return FromCameraInfo(*state_->image_info, state_->options.hand_camera_info);
}

ImageU8 TopicRobot::Overview() {
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  if (!s.options.ground_truth || s.options.overview.empty()) return {};
  s.WaitFor(lock, 1.0, [&] { return s.overview != nullptr; });
  const sensor_msgs::ImageConstPtr msg = s.overview;
  lock.unlock();
  if (!msg) return {};
  try {
    return RgbFromImageMsg(*msg, s.options.overview);
  } catch (const Error&) {
    return {};
  }
}

void TopicRobot::TakeServoReference(const ServoSimulationParams& params, ServoSimulationResult* servo,
                                    GoalSolutions* goal) {
  State& s = *state_;
  const TopicRobotOptions& o = s.options;
  params.Validate();
  servo->X_goal = s.task.goal_X_WC;
  servo->arm_joints = s.chain.joint_names();
  ImageU8 mask;
  if (!o.reference_dir.empty()) {
    ServoReference r = LoadServoReference(o.reference_dir);
    mask = r.mask;
    servo->reference = MakeServoReference(std::move(r.image), r.intrinsics, params.servo.features, std::move(r.mask),
                                          std::move(r.depth));
  } else {
    vsrrt_msgs::ServoReferenceConstPtr msg;
    {
      std::unique_lock<std::mutex> lock(s.mutex);
      s.WaitFor(lock, o.topic_timeout, [&] { return s.reference != nullptr; });
      msg = s.reference;
    }
    if (!msg) Throw("no servo reference on {} within {} s", o.reference, o.topic_timeout);
    const std::string what = o.reference;
    ImageU8 image = RgbFromImageMsg(msg->image, what + ": image");
    if (!msg->mask.data.empty()) mask = MonoFromImageMsg(msg->mask, what + ": mask");
    ImageF depth;
    if (!msg->depth.data.empty()) depth = DepthFromImageMsg(msg->depth, what + ": depth");
    const CameraIntrinsics K = FromCameraInfo(msg->camera_info, what + ": camera_info");
    servo->reference = WithErrorContext(what, [&] {
      return MakeServoReference(std::move(image), K, params.servo.features, ImageU8(mask), std::move(depth));
    });
    if (!msg->joint_state.name.empty()) {
      try {
        servo->q_reference = JointPositionsFromState(msg->joint_state, s.chain.joint_names(), what + ": joint_state");
      } catch (const Error&) {
        servo->q_reference = VectorX();
      }
    }
  }
  servo->robot_mask_pixels = 0;
  for (std::uint8_t v : mask.data) servo->robot_mask_pixels += v == 0;
  servo->reference_position_error_mm = NAN;
  if (o.ground_truth) {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.reference_pose_truth) {
      servo->X_reference = FromPoseMsg(s.reference_pose_truth->pose, s.Truth("reference_camera_pose"));
      servo->reference_position_error_mm = 1e3 * PositionError(servo->X_reference, s.task.goal_X_WC);
    }
  }
  const std::optional<VectorX> q_nominal =
      SolveGoal(*s.model, s.task.base_link, s.task.camera_link, s.task.goal_X_WC, JointPositions());
  if (!q_nominal) Throw("the goal {} is out of reach of the nominal model's IK", ToString(s.task.goal_X_WC));
  goal->q_nominal = *q_nominal;
  goal->q_true = VectorX();
}

std::optional<Pose> TopicRobot::TrueCameraPose() {
  State& s = *state_;
  if (!s.options.ground_truth) return std::nullopt;
  const ros::Time now = ros::Time::now();
  std::unique_lock<std::mutex> lock(s.mutex);
  if (!s.WaitFor(lock, s.options.topic_timeout, [&] { return !s.truth_poses.empty() && s.truth_poses.back().first >= now; }))
    Throw("no ground truth on {} after {:.3f} s", s.Truth("hand_camera_pose"), now.toSec());
  return s.truth_poses.back().second;
}

void TopicRobot::ResetContacts() {
  State& s = *state_;
  if (!s.options.ground_truth) return;
  const ros::Time now = ros::Time::now();
  std::unique_lock<std::mutex> lock(s.mutex);
  s.contacts_baseline = s.ContactsAfter(lock, now);
}

std::optional<ContactTally> TopicRobot::Contacts() {
  State& s = *state_;
  if (!s.options.ground_truth) return std::nullopt;
  const ros::Time now = ros::Time::now();
  std::unique_lock<std::mutex> lock(s.mutex);
  return ContactsBetween(s.contacts_baseline, s.ContactsAfter(lock, now));
}

}  // namespace vsrrt::ros1
