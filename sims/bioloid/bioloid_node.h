#pragma once

#include <memory>

#include "engine/core/module.h"
#include "engine/core/registry.h"
#include "sims/bioloid/bioloid_bus.h"
#include "sims/bioloid/ir_filter.h"
#include "sims/bioloid/spider_model.h"
#include "sims/render/scene_source.h"

namespace skygraph {

// The spider's parts and the wall as render shapes, with a camera that follows the body.
void appendSpiderScene(const bioloid::SpiderModel& model, render::Scene& scene);

// The Bioloid King Spider of thesis section 2.4.3 as a robot node: each control cycle it sends
// the 18 goal angles of `command` to the servos, lets the cycle pass and reads the joint angles
// and the IR distance, filtered into d_IR and v_IR. `connection` says where the robot is: the
// ODE model of sims/bioloid, or the servo bus of drivers/ (bioloid_bus.h) at `port`.
class BioloidNode final : public Module, public render::SceneSource {
 public:
  static NodeInfo info() {
    return {"Bioloid", "sim",
            "The ROBOTIS Bioloid King Spider of thesis sections 2.4.3 and 4.5.3: 18 AX-12 servos "
            "(q1..q18, SkyAI's numbering and angle limits) and an IR distance sensor facing a "
            "wall. With connection \"simulation\" it is the ODE model of sims/bioloid (about "
            "1.6 kg; each servo a position loop with the AX-12's 1.5 Nm and 59 rpm). Each "
            "control cycle (the thesis's 0.1 s) it applies `command` (18 goal angles in rad, "
            "clamped to the limits) and publishes the joint angles, the IR distance and its "
            "low-pass filtered d_IR and v_IR (0.5 Hz, Q 0.8, as SkyAI), in centimetres by default "
            "(ir_unit). `wall_contact` says a "
            "part touched the wall. A simulation that becomes unstable ends the episode with "
            "reason \"unstable\". With connection \"port\" the same happens through the "
            "Dynamixel bus at `port` (a USB2Dynamixel, or skygraph-busim's pty): one SYNC_WRITE "
            "of the goals a cycle, the positions as the AX-12 reports them (0..1023 over 300 "
            "degrees), the AX-S1's IR and obstacle flag (wall_contact); a bus error stops the "
            "run naming the servo, with torque off; the operator's keys end the episode "
            "(reason \"operator\") or stop the robot (\"emergency_stop\")."};
  }

  Param<std::string> connection{this, "connection", "simulation",
                                "Where the robot is: \"simulation\", the ODE King Spider, or "
                                "\"port\", the servo bus at `port` and `baud`."};
  Param<std::string> port{this, "port", "",
                          "With connection \"port\": the servo bus's serial port (a "
                          "USB2Dynamixel: /dev/ttyUSB0; the simulator: the pty skygraph-busim "
                          "prints)."};
  Param<int> baud{this, "baud", 1000000,
                  "With connection \"port\": the bus's baud rate (the AX-12's factory "
                  "1000000; a Bioloid set up through its CM-5 may run at 57600).",
                  {.min = 57600, .max = 1000000}};
  Param<int> sensor_id{this, "sensor_id", 100, "With connection \"port\": the AX-S1's id.",
                       {.min = 0, .max = 253}};
  Param<int> reply_timeout{this, "reply_timeout", 20,
                           "With connection \"port\": how long each servo's reply is awaited "
                           "(ms; 2 retries follow). 20 suits a robot; a simulator on a busy "
                           "machine may need more.",
                           {.min = 1, .max = 1000, .unit = "ms"}};
  Param<bool> pace{this, "pace", true,
                   "With connection \"port\": wait out each control cycle on the wall clock, as "
                   "a real robot needs; false only against skygraph-busim --clock lockstep, "
                   "whose simulation lets a cycle pass per SYNC_WRITE."};
  Param<Eigen::VectorXd> start_angles{
      this, "start_angles", startPose(),
      "The 18 joint angles (rad) each episode starts from; default the BioloidML-crawling pose "
      "q1 = -q2 = -pi/9, q3..q18 = 0 (section 2.4.3)."};
  Param<double> wall_distance{this,
                              "wall_distance",
                              1.0,
                              "The IR reading at the start: how far the wall stands ahead of "
                              "the sensor (in simulation; on a port, where the robot stands).",
                              {.min = 0.05, .unit = "m"}};
  Param<double> ir_range{this,
                         "ir_range",
                         1.5,
                         "The IR sensor's largest reading; it reads this when it looks away.",
                         {.min = 0.05, .unit = "m"}};
  Param<double> ir_unit{this,
                        "ir_unit",
                        0.01,
                        "The length of one unit of the distance outputs: centimetres by default. "
                        "SkyAI's d_IR was the AX-S1's reading turned into a unit of a few "
                        "centimetres, (255 + 28.4) / (raw + 28.4); in centimetres eq. 2.22's 0.15 "
                        "and the thesis's temperature 0.1 keep the scale they had.",
                        {.min = 1e-6, .unit = "m"}};
  Param<std::string> stepper{this,
                             "stepper",
                             "exact",
                             "ODE's solver: \"exact\" (dWorldStep) or \"quick\" (dWorldQuickStep, "
                             "solver_iterations per 2 ms step).",
                             {.choices = {"exact", "quick"}}};
  Param<int> solver_iterations{
      this, "solver_iterations", 20, "Iterations of ODE's quick stepper per step.", {.min = 1}};

  Slot<EpisodeInfo> episode_start{this, "episode_start", handler<&BioloidNode::onEpisodeStart>,
                                  "Puts the robot in its start pose, the wall ahead."};
  Slot<StepInfo> control_step{this, "control_step", handler<&BioloidNode::onControlStep>,
                              "Sends `command` and lets one control cycle pass."};
  InPort<Eigen::VectorXd> command{
      this, "command", "18 goal joint angles (rad).", {.required = false}};
  OutPort<Eigen::VectorXd> joint_angles{this, "joint_angles", &q_,
                                        "x_w of section 2.4.3: the 18 joint angles (rad)."};
  OutPort<double> distance{this, "distance", &distance_,
                           "The IR sensor's raw reading (in ir_unit, cm by default)."};
  OutPort<double> d_ir{this, "d_ir", &d_ir_, "d_IR, the low-pass filtered distance (ir_unit)."};
  OutPort<double> v_ir{this, "v_ir", &v_ir_,
                       "v_IR, the filtered velocity towards the wall from d_IR (ir_unit/s)."};
  OutPort<bool> wall_contact{this, "wall_contact", &wall_contact_,
                             "A part of the robot touched the wall during the last cycle."};
  Signal<EpisodeEnd> end{this, "end", "\"unstable\" when the simulation blows up."};

  std::vector<ConfigProblem> configure() override;
  void reset() override;

  const bioloid::SpiderModel& model() const { return *model_; }
  void appendScene(render::Scene& scene) const override;
  static Eigen::VectorXd startPose();

 private:
  void onEpisodeStart(const EpisodeInfo&);
  void onControlStep(const StepInfo& step);
  void placeAtStart();
  void publish();
  void publishBus(const bioloid::BusReading& r);
  void stepOnBus(const StepInfo& step);

  std::unique_ptr<bioloid::SpiderModel> model_;
  std::unique_ptr<bioloid::BioloidBus> bus_;
  std::vector<bool> clamp_warned_;  // per joint, this episode
  bioloid::IRFilter filter_;
  Eigen::VectorXd q_ = Eigen::VectorXd::Zero(bioloid::kJointCount);
  double distance_ = 0, d_ir_ = 0, v_ir_ = 0;
  bool wall_contact_ = false;
  bool ended_ = false;
};

}  // namespace skygraph
