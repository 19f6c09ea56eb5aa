#!/usr/bin/env python3
"""Writes the BioloidML graphs of thesis section 4.5.3: the King Spider crawling towards a wall.

The two learning graphs share the robot, its 5-DoF configuration, the task, the BFs and the
learner and differ in the action space (DCOB or Grid3), so they come from one function, as the
humanoid's do. Run it from anywhere: python3 graphs/bioloid/generate_graphs.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DEG = math.pi / 180

# The reduced joints' ranges for the 3x3x3x3x3 BF grid: those of SkyAI's King Spider agents
# (the limits ql_grid1.agent puts on the reduced targets): q1 in [-45, -20] degrees, the
# thigh-shank groups and the rear thighs in [-90, 90], the middle hips in [-45, 45].
Q_MIN = [-45 * DEG, -90 * DEG, -45 * DEG, -90 * DEG, -90 * DEG]
Q_MAX = [-20 * DEG, 90 * DEG, 45 * DEG, 90 * DEG, 90 * DEG]

METHODS = {
    "dcob": "DCOB (section 4.3: C_p = q_ND, C_d = 0, I = {0.5}, F_abbrev = 1, eqs. 4.35-4.38; "
            "|A| = 243 actions towards the BF centres)",
    "grid3": "the grid action set Grid3 (section 4.5.2: every reduced joint's goal moved by 0, "
             "+pi/12 or -pi/12 for T_G = 0.1 s; |A| = 243)",
}

TASK_TEXT = ("The King Spider (18 AX-12 servos) learns to crawl towards a wall: r = v_IR - "
             "0.15 (eq. 2.22), v_IR the low-pass filtered velocity from the IR distance d_IR "
             "(in centimetres); "
             "each episode starts in the pose q1 = -q2 = -pi/9, q3..q18 = 0 and ends after 50 s "
             "or when the robot touches the wall.")


STEPPER_PARAM = {"value": "quick", "help": "ODE's solver for the King Spider: \"quick\" (a "
                 "third of the exact stepper's time per episode) or \"exact\"."}


# Where the robot is: the same graph runs on the simulation, through the servo bus against
# skygraph-busim, and on a real King Spider, by changing these (README "Bioloid through the bus").
CONNECTION_PARAMS = {
    "connection": {"value": "simulation", "help": "\"simulation\" (the ODE King Spider) or "
                   "\"port\" (the servo bus at `port`)."},
    "port": {"value": "", "help": "With connection \"port\": the serial port (/dev/ttyUSB0 for "
             "a USB2Dynamixel, or the pty skygraph-busim prints)."},
    "baud": {"value": 1000000, "help": "With connection \"port\": the bus's baud rate."},
    "reply_timeout": {"value": 20, "help": "With connection \"port\": ms a servo's reply is "
                      "awaited (2 retries follow); more for a simulator on a busy machine."},
    "pace": {"value": True, "help": "With connection \"port\": keep the 0.1 s cycle on the "
             "wall clock (a real robot); false against skygraph-busim --clock lockstep."},
}
ROBOT_PARAMS = {"connection": "$connection", "port": "$port", "baud": "$baud", "pace": "$pace",
                "reply_timeout": "$reply_timeout",
                "stepper": "$stepper"}


def robot_nodes():
    return [
        {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.1}},
        {"id": "robot", "type": "Bioloid", "params": dict(ROBOT_PARAMS)},
        {"id": "dof", "type": "BioloidDoF", "params": {"dof": 5}},
        {"id": "task", "type": "BioloidTask", "params": {"max_time": "$max_time"}},
    ]


def graph(method):
    bf = {"id": "bf", "type": "NGnet", "params": {
        "noise_center": 0, "noise_inverse_variance": 0, "noise_inverse_covariance": 0,
        "allocation": "grid", "min": Q_MIN, "max": Q_MAX, "counts": [3, 3, 3, 3, 3],
        "inverse_variance": []}}
    if method == "dcob":
        act = {"id": "act", "type": "DCOB", "params": {"interval_factors": [0.5], "f_abbrev": 1.0,
                                                        "controller": "target"}}
    else:
        act = {"id": "act", "type": "GridActions", "params": {
            "n_grid": 3, "dphi": math.pi / 12, "duration": 0.1, "controller": "target"}}
    nodes = robot_nodes() + [
        bf, act, {"id": "q", "type": "LinearQ"},
        {"id": "learner", "type": "QLambda", "params": {
            "gamma": 0.9, "lambda": 0.9, "alpha0": "$alpha0", "alpha_decay": 0.002,
            "tau0": "$tau0", "tau_decay": 0.004}},
    ]
    L = [
        ("loop.episode_start", "robot.episode_start"),
        ("loop.episode_start", "task.episode_start"),
        ("loop.episode_start", "learner.episode_start"),
        ("loop.control_step", "act.control_step"),
        ("loop.control_step", "robot.control_step"),
        ("loop.control_step", "task.control_step"),
        ("robot.joint_angles", "dof.whole_angles"),
        ("act.command", "dof.command"),
        ("dof.whole_command", "robot.command"),
        ("dof.joint_angles", "bf.state"),
        ("dof.joint_angles", "act.state"),
        ("bf.features", "learner.features"),
        ("bf.size", "q.feature_count"),
        ("q.avf", "learner.avf"),
    ]
    if method == "dcob":
        L += [("bf.features", "act.features"), ("bf.bfs", "act.bfs")]
    L += [
        ("act.size", "q.action_count"),
        ("learner.action", "act.execute"),
        ("learner.action", "loop.action"),
        ("act.action_end", "learner.action_end"),
        ("robot.v_ir", "task.v_ir"),
        ("robot.wall_contact", "task.wall_contact"),
        ("task.reward", "learner.reward"),
        ("task.reward", "loop.reward"),
        ("robot.end", "loop.end_episode"),
        ("task.end", "loop.end_episode"),
        ("loop.episode_end", "learner.episode_end"),
    ]
    desc = (f"BioloidML-crawling with {METHODS[method]} on LFA-NGnet (thesis section 4.5.3). "
            f"{TASK_TEXT} 5-DoF configuration of section 2.4.3 ({{q1,q2}}, {{q3..q6}}, {{q7,q8}}, "
            "{q9..q12}, {q15,q16} coupled; q13 = q14 = q17 = q18 = 0), BFs on a 3x3x3x3x3 grid "
            "over the reduced joint angles. Peng's Q(lambda), gamma = lambda = 0.9, alpha = 0.3 "
            "exp(-0.002 N_eps), Boltzmann tau = 0.1 exp(-0.004 N_eps). Commands are the goal "
            "angles of the AX-12 servos, sent every 0.1 s. The robot is the ODE simulation "
            "(graph parameter connection \"simulation\") or the servo bus at `port` "
            "(connection \"port\").")
    return {
        "skygraph": 1,
        "name": f"BioloidML-crawling, King Spider 5-DoF, {method.upper()}",
        "description": desc,
        "params": {
            "max_time": {"value": 50.0, "help": "Episode time limit in seconds (thesis: 50)."},
            "alpha0": {"value": 0.3, "help": "Initial step size of Q(lambda) (section 4.5.3)."},
            "tau0": {"value": 0.1, "help": "Initial Boltzmann temperature (section 4.5.3)."},
            "stepper": STEPPER_PARAM,
            **CONNECTION_PARAMS,
        },
        "run": {"episodes": 80, "seed": 1},
        "nodes": nodes,
        "links": [{"from": a, "to": b} for a, b in L],
    }


def stand_graph():
    return {
        "skygraph": 1,
        "name": "The King Spider, standing",
        "description": "The Bioloid King Spider of thesis section 2.4.3 in ODE, holding the "
                       "BioloidML-crawling start pose (q1 = -q2 = -pi/9, the other joints 0) in "
                       "front of its wall for 5 s. No learner: this graph shows the robot and "
                       "checks the simulation (`skygraph-run render graphs/bioloid/stand.json` "
                       "draws it). The learning graphs of section 4.5.3 are crawl_dcob.json and "
                       "crawl_grid3.json.",
        "params": {"max_time": {"value": 5.0, "help": "How long the robot stands (s)."},
                   "stepper": STEPPER_PARAM, **CONNECTION_PARAMS},
        "run": {"episodes": 1},
        "nodes": [
            {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.1, "max_time": "$max_time"}},
            {"id": "robot", "type": "Bioloid", "params": dict(ROBOT_PARAMS)},
        ],
        "links": [{"from": a, "to": b} for a, b in [
            ("loop.episode_start", "robot.episode_start"),
            ("loop.control_step", "robot.control_step"),
            ("robot.end", "loop.end_episode"),
        ]],
    }


# Canvas positions, as the humanoid graphs: robot, DoF and BFs along the top, task, actions and
# learner below.
LAYOUT = {
    "loop": (0, 0), "robot": (300, 0), "dof": (600, 0), "bf": (900, 0), "q": (1200, 0),
    "task": (300, 320), "act": (600, 320), "learner": (900, 320),
}


def write(path, g):
    g["ui"] = {"nodes": {n["id"]: {"x": LAYOUT[n["id"]][0], "y": LAYOUT[n["id"]][1]}
                         for n in g["nodes"]}}
    with open(path, "w") as f:
        json.dump(g, f, indent=2)
        f.write("\n")


def main():
    for m in METHODS:
        write(os.path.join(HERE, f"crawl_{m}.json"), graph(m))
    write(os.path.join(HERE, "stand.json"), stand_graph())


if __name__ == "__main__":
    main()
