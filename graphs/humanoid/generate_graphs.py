#!/usr/bin/env python3
"""Writes the HumanoidML graphs of thesis sections 4.5.2 (crawl/, turn/, collect/) and 6.6.2 (crawl_ch6/).

The graphs share one environment (Humanoid, HumanoidDoF, HumanoidTask) and differ in the DoF
configuration, the BF allocation and the action space, so they are generated from one table
rather than edited by hand forty times. Run it from anywhere: python3 graphs/humanoid/generate_graphs.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
PI = math.pi

# Reduced-joint ranges (radians) from ../shared/data/humanoid01.md. A leg group spans the
# intersection of its joints' ranges, each joint entering with its coupling sign (the 4-DoF
# leg folds hip +u, knee -u, ankle +u; mirrored roll joints enter with their sign). An arm
# group spans its shoulder's range: the elbow follows until its own stop, as the 3-DoF grid of
# the SkyAI benchmark (shoulder -pi/2 .. pi) does.
ARM_PITCH = [-0.5 * PI, 0.99 * PI]
ELBOW = [-0.5 * PI, 0.5 * PI]
HIP = [-0.5 * PI, 0.5 * PI]
KNEE = [-0.78 * PI, PI / 18]
ANKLE = [-PI, PI]
HIP_ROLL = [-0.5 * PI, PI / 9]
SHOULDER_ROLL = [-0.99 * PI, PI / 12]
RANGES = {
    3: [ARM_PITCH, HIP, KNEE],  # the ankles (-u) have room for the whole knee range
    # SkyAI's 4-DoF leg BFs span [-pi, pi], wider than the fold's joint ranges allow.
    4: [ARM_PITCH, ARM_PITCH, [-PI, PI], [-PI, PI]],
    5: [ARM_PITCH, ELBOW, HIP, KNEE, ANKLE],
    6: [ARM_PITCH, ELBOW, HIP, KNEE, ANKLE, HIP_ROLL],
    7: [ARM_PITCH, ELBOW, HIP, KNEE, ANKLE, HIP_ROLL, SHOULDER_ROLL],
}

# name -> (DoF, BF allocation)
CONDITIONS = {
    "3dof_grid": (3, ("grid", [5, 5, 5])),
    "4dof_grid": (4, ("grid", [4, 4, 4, 4])),
    "5dof_dyn": (5, ("file", "../bfs/5dof_dyn.json")),
    "5dof_grid": (5, ("grid", [3, 3, 3, 3, 3])),
    "5dof_sprdmp": (5, ("spring_damper", 300)),
    "6dof_sprdmp": (6, ("spring_damper", 300)),
    "7dof_sprdmp": (7, ("spring_damper", 600)),
}
# Table 4.1: Grid5 and WF5 only where the thesis ran them.
GRID5 = {"3dof_grid", "4dof_grid", "5dof_dyn"}

METHODS = {
    "dcob": "DCOB on LFA-NGnet",
    "wf_dcob": "WF-DCOB with wire-fitting",
    "grid3": "the grid action set Grid3 on LFA-NGnet",
    "wf3": "wire-fitting initialized on Grid3 (WF3)",
    "grid5": "the grid action set Grid5 on LFA-NGnet",
    "wf5": "wire-fitting initialized on Grid5 (WF5)",
}

TASK_TEXT = {
    "crawling": "crawl forward along x (eqs. 2.16-2.18: 50 dc_0x minus the step cost and 4 per "
                "fall; the episode ends after 20 s or once the return drops below -40)",
    "crawling_4dof": "crawl forward (eqs. 4.31-4.34, the reward of the 4-DoF variant and of "
                     "chapter 6: movement along the body axis, a penalty on turning, 4 per fall)",
    "turning": "turn about the z axis (eqs. 2.19-2.21: 2.5 omega_z minus the step cost, the "
               "x-y movement and 4 per body fall or 0.1 per head touch)",
}

# Section 4.5.2's state for BFs over global state and joints: eq. 6.20 (5-DoF-Dyn), where q_ND
# and dq_ND sit at offsets 5 and 11 + N_D.
def selection(n_d, at):
    dim = 11 + 2 * n_d
    return [[1.0 if c == at + r else 0.0 for c in range(dim)] for r in range(n_d)]


# Learning schedules: section 4.5.2's, and that of chapter 6's behavior modules (section 6.6.2:
# tau = 2 exp(-0.02 N_eps), alpha = max(0.05, 0.3 exp(-0.002 N_eps))), with which the 3-DoF
# crawl is learned in about 120 episodes instead of 600.
SCHEDULES = {
    "ch4": {"tau0": 5.0, "tau_decay": 0.004, "alpha_min": 0.0,
            "text": "alpha = 0.3 exp(-0.002 N_eps), Boltzmann tau = 5 exp(-0.004 N_eps)",
            "where": "section 4.5.2"},
    "ch6": {"tau0": 2.0, "tau_decay": 0.02, "alpha_min": 0.05,
            "text": "alpha = max(0.05, 0.3 exp(-0.002 N_eps)), Boltzmann tau = 2 exp(-0.02 N_eps) "
                    "(the schedule of chapter 6's behavior modules, section 6.6.2)",
            "where": "section 6.6.2"},
}


# Chapter 6's single-module conditions (section 6.6.2): WF-DCOB-{3,4,5,6,7} and DCOB-3, each
# DoF configuration with its default BFs of chapter 2, and eq. 4.34's reward for every one of
# them. The thesis gives no start pose for chapter 6; LS fusion moves a run between these
# configurations, so they share one: chapter 2's standing start (the lying one is SkyAI's 4-DoF
# setting of chapter 4).
CH6 = {3: "3dof_grid", 4: "4dof_grid", 5: "5dof_dyn", 6: "6dof_sprdmp", 7: "7dof_sprdmp"}


def graph(cond, method, task, schedule="ch4", lying=None, fqi=False):
    sch = SCHEDULES[schedule]
    n_d, (alloc, spec) = CONDITIONS[cond]
    over_state = alloc == "file"  # 5-DoF-Dyn's BFs live in eq. 6.20's state
    bf_in = "dof.state" if over_state else "dof.joint_angles"
    lo = [r[0] for r in RANGES[n_d]]
    hi = [r[1] for r in RANGES[n_d]]
    bf = {"id": "bf", "type": "NGnet", "params": {"noise_center": 0, "noise_inverse_variance": 0,
                                                  "noise_inverse_covariance": 0}}
    if alloc == "grid":
        bf["params"].update({"allocation": "grid", "min": lo, "max": hi, "counts": spec,
                             "inverse_variance": []})
    elif alloc == "spring_damper":
        bf["params"].update({"allocation": "spring_damper", "min": lo, "max": hi, "count": spec,
                             "save_bfs": "bfs.json"})
    else:
        bf["params"].update({"allocation": "file", "bf_file": spec})
    if lying is None:
        lying = task == "crawling_4dof"
    f_abbrev = 0.5 if n_d == 4 else 1.0
    cp = {"cp": selection(n_d, 5)} if over_state else {}
    continuous = method in ("wf_dcob", "wf3", "wf5")
    if method == "dcob":
        act = {"id": "act", "type": "DCOB", "params": {"interval_factors": [0.075, 0.1, 0.2],
               "f_abbrev": f_abbrev, "controller": "target", **cp}}
    elif method == "wf_dcob":
        act = {"id": "act", "type": "WFDCOB", "params": {
            "interval_ranges": [[0.05, 0.1], [0.1, 0.2], [0.2, 0.3]], "f_abbrev": f_abbrev,
            "controller": "target", **cp}}
    else:
        n_grid = 3 if method in ("grid3", "wf3") else 5
        act = {"id": "act", "type": "GridWires" if continuous else "GridActions",
               "params": {"n_grid": n_grid, "duration": 0.1, "controller": "target", **cp}}
    q = {"id": "q", "type": "WireFitting" if continuous else "LinearQ"}
    nodes = [
        {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.005}},
        {"id": "robot", "type": "Humanoid", "params": {"start_pose": "lying" if lying else "standing"}},
        {"id": "dof", "type": "HumanoidDoF", "params": {"dof": n_d}},
        # No extra penalty for an unstable simulation: the thesis has none (the episode just ends).
        {"id": "task", "type": "HumanoidTask", "params": {"task": task, "max_time": "$max_time",
                                                          "unstable_penalty": 0}},
        bf, act, q,
        {"id": "learner", "type": "QLambda", "params": {
            "gamma": 0.9, "lambda": 0.9, "alpha0": "$alpha0", "alpha_decay": 0.002,
            **({"alpha_min": sch["alpha_min"]} if sch["alpha_min"] else {}),
            "tau0": "$tau0", "tau_decay": sch["tau_decay"]}},
    ]
    L = [
        ("loop.episode_start", "robot.episode_start"),
        ("loop.episode_start", "task.episode_start"),
        ("loop.episode_start", "learner.episode_start"),
        ("loop.control_step", "act.control_step"),
        ("loop.control_step", "robot.control_step"),
        ("loop.control_step", "task.control_step"),
        ("robot.state", "dof.whole_state"),
        ("act.command", "dof.command"),
        ("dof.whole_command", "robot.command"),
        (bf_in, "bf.state"),
        (bf_in, "act.state"),
        ("bf.features", "learner.features"),
        ("bf.size", "q.feature_count"),
        ("q.avf", "learner.avf"),
    ]
    if method in ("dcob", "wf_dcob"):
        L += [("bf.features", "act.features"), ("bf.bfs", "act.bfs")]
    if continuous:
        L += [("act.wires", "q.wires"), ("learner.continuous_action", "act.execute")]
    else:
        L += [("act.size", "q.action_count"), ("learner.action", "act.execute")]
    L += [
        ("learner.action", "loop.action"),
        ("act.action_end", "learner.action_end"),
        ("act.action_end", "task.action_end"),
        ("robot.state", "task.state"),
        ("act.command", "task.command"),
        ("robot.body_contact", "task.body_contact"),
        ("robot.head_contact", "task.head_contact"),
        ("task.reward", "learner.reward"),
        ("task.reward", "loop.reward"),
        ("robot.end", "task.sim_end"),
        ("robot.end", "loop.end_episode"),
        ("task.end", "loop.end_episode"),
        ("loop.episode_end", "learner.episode_end"),
    ]
    # Q(lambda) combined with fitted Q iteration (section 2.1.2) with section 7.2's N_FQI, N_smp
    # and step size; its gamma is the learner's. Its episode_end follows the learner's, so the
    # episode's last four-tuple is stored before the episode is ranked.
    if fqi:
        nodes.append({"id": "fqi", "type": "FittedQIteration", "params": {
            "n_fqi": 3, "n_smp": 10, "alpha": 0.05, "gamma": 0.9, "memory_episodes": 10}})
        L += [("q.avf", "fqi.avf"), ("learner.transition", "fqi.transition"),
              ("loop.episode_end", "fqi.episode_end")]
    alloc_text = {"grid": f"BFs on a {'x'.join(map(str, spec)) if alloc == 'grid' else ''} grid "
                          "over the reduced joint angles",
                  "spring_damper": f"{spec} BFs spread by the spring-damper allocation (appendix "
                                   "A) over the reduced joint angles, saved to bfs.json in the run "
                                   "directory",
                  "file": "202 BFs of the dynamics-based allocation over eq. 6.20's state, read "
                          "from graphs/humanoid/bfs/5dof_dyn.json (made by "
                          "graphs/humanoid/collect/5dof_random.json)"}[alloc]
    label = cond.replace("dof", "-DoF").replace("_grid", "-Grid").replace("_dyn", "-Dyn") \
                .replace("_sprdmp", "-SprDmp")
    task_name = {"crawling": "crawling", "crawling_4dof": "crawling", "turning": "turning"}[task]
    where = ("section 6.6.2, one of figure 6.6's single-module conditions"
             if schedule == "ch6" and task == "crawling_4dof" else "section 4.5.2, table 4.1")
    start = ("It starts lying face down (SkyAI's 4-DoF pose). " if lying and task == "crawling_4dof"
             else "It starts standing. " if task == "crawling_4dof" else "")
    desc = (f"HumanoidML-{task_name} with {label} and {METHODS[method]} (thesis {where}). "
            f"The 17-joint humanoid learns to {TASK_TEXT[task]}. {start}{n_d}-DoF "
            f"configuration of section 2.4.2, {alloc_text}. Peng's Q(lambda), gamma = lambda = "
            f"0.9, {sch['text']}. Actions "
            "end in target joint angles for the robot's own PD servos (5 ms control cycle).")
    if fqi:
        desc += (" Q(lambda) is combined with fitted Q iteration (section 2.1.2): every 3 "
                 "episodes one FQI iteration refits Q over the four-tuples of the top 10 episodes "
                 "by return (eqs. 2.2-2.3, constant step 0.05 as in section 7.2).")
    return {
        "skygraph": 1,
        "name": f"HumanoidML-{task_name}, {label}, {method.upper().replace('_', '-')}"
                + (", Q(lambda) + FQI" if fqi else ""),
        "description": desc,
        "params": {
            "max_time": {"value": 20.0, "help": "Episode time limit in seconds (thesis: 20)."},
            "alpha0": {"value": 0.3, "help": "Initial step size of Q(lambda) (section 4.5.2)."},
            "tau0": {"value": sch["tau0"], "help": f"Initial Boltzmann temperature ({sch['where']})."},
        },
        "run": {"episodes": 1000, "seed": 1},
        "nodes": nodes,
        "links": [{"from": a, "to": b} for a, b in L],
    }


# LS fusion (section 6.6.2): the six DoF configurations as space pairs, each with its default
# BFs over the reduced joint angles, which LS-freeing maps (eqs. 6.15-6.16). 5-DoF takes its
# 3^5 grid rather than the dynamics-based BFs of 5-DoF-Dyn: those live in eq. 6.20's state, to
# which 3-DoF's angle BFs cannot be freed. X_16 has no default BFs (no LS-scratch there); its
# one-BF template only carries the wiring.
LSF_SPACES = {3: "3dof_grid", 4: "4dof_grid", 5: "5dof_grid", 6: "6dof_sprdmp", 7: "7dof_sprdmp",
              16: None}


def lsf_graph():
    sch = SCHEDULES["ch6"]
    nodes = [
        {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.005}},
        {"id": "robot", "type": "Humanoid", "params": {"start_pose": "standing"}},
        {"id": "task", "type": "HumanoidTask", "params": {"task": "crawling_4dof",
                                                          "max_time": "$max_time",
                                                          "unstable_penalty": 0}},
        {"id": "lsf", "type": "LSFusion", "params": {
            "spaces": ",".join(f"s{n}" for n in LSF_SPACES), "no_default_bfs": "s16",
            "task_name": "crawling", "f_ucb": 2.0, "alpha_R": 0.05, "n_lsbh": 10, "n_lssp": 20,
            "tau_lsd0": 20.0, "tau_lsd_decay": 0.004, "sigma_th": 0.2, "f_accel": 0.95,
            "transfer_tau0": 0.1, "transfer_tau_decay": 0.02}},
    ]
    L = [
        ("loop.episode_prepare", "lsf.episode_prepare"),
        ("loop.episode_start", "robot.episode_start"),
        ("loop.episode_start", "task.episode_start"),
        ("loop.episode_start", "lsf.episode_start"),
        # The behavior's action node steps before the robot, as in a single-module graph.
        ("loop.control_step", "lsf.control_step"),
        ("loop.control_step", "robot.control_step"),
        ("loop.control_step", "task.control_step"),
        ("robot.state", "task.state"),
        ("robot.body_contact", "task.body_contact"),
        ("robot.head_contact", "task.head_contact"),
        ("task.reward", "loop.reward"),
        ("robot.end", "task.sim_end"),
        ("robot.end", "loop.end_episode"),
        ("task.end", "loop.end_episode"),
        ("loop.episode_end", "lsf.episode_end"),
    ]
    for n_d, cond in LSF_SPACES.items():
        s = f"s{n_d}"
        bf = {"id": f"{s}_bf", "type": "NGnet", "params": {
            "noise_center": 0, "noise_inverse_variance": 0, "noise_inverse_covariance": 0}}
        if cond is None:
            bf["params"].update({"allocation": "grid", "min": [-PI] * n_d, "max": [PI] * n_d,
                                 "counts": [1] * n_d, "inverse_variance": []})
        else:
            lo = [r[0] for r in RANGES[n_d]]
            hi = [r[1] for r in RANGES[n_d]]
            alloc, spec = CONDITIONS[cond][1]
            if alloc == "grid":
                bf["params"].update({"allocation": "grid", "min": lo, "max": hi, "counts": spec,
                                     "inverse_variance": []})
            else:
                bf["params"].update({"allocation": "spring_damper", "min": lo, "max": hi,
                                     "count": spec})
        nodes += [
            {"id": f"{s}_dof", "type": "HumanoidDoF", "params": {"dof": n_d}},
            bf,
            {"id": f"{s}_act", "type": "WFDCOB", "params": {
                "interval_ranges": [[0.05, 0.1], [0.1, 0.2], [0.2, 0.3]],
                "f_abbrev": 0.5 if n_d == 4 else 1.0, "controller": "target"}},
            {"id": f"{s}_q", "type": "WireFitting"},
            {"id": f"{s}_learner", "type": "QLambda", "params": {
                "gamma": 0.9, "lambda": 0.9, "alpha0": "$alpha0", "alpha_decay": 0.002,
                "alpha_min": sch["alpha_min"], "tau0": "$tau0", "tau_decay": sch["tau_decay"]}},
        ]
        L += [
            ("robot.state", f"{s}_dof.whole_state"),
            (f"{s}_dof.joint_angles", f"{s}_bf.state"),
            (f"{s}_dof.joint_angles", f"{s}_act.state"),
            (f"{s}_bf.features", f"{s}_learner.features"),
            (f"{s}_bf.size", f"{s}_q.feature_count"),
            (f"{s}_q.avf", f"{s}_learner.avf"),
            (f"{s}_bf.features", f"{s}_act.features"),
            (f"{s}_bf.bfs", f"{s}_act.bfs"),
            (f"{s}_act.wires", f"{s}_q.wires"),
            (f"{s}_learner.continuous_action", f"{s}_act.execute"),
            (f"{s}_act.action_end", f"{s}_learner.action_end"),
        ]
    return {
        "skygraph": 1,
        "name": "HumanoidML-crawling, LS fusion (LSF)",
        "description": (
            "HumanoidML-crawling learned by learning-strategy fusion (thesis section 6.6.2, "
            "figures 6.3-6.6, table 6.1). The LSFusion node generates WF-DCOB behavior modules "
            "while the robot learns: LS-scratch in the 3-, 4-, 5-, 6- and 7-DoF configurations, "
            "LS-accelerating (f_accel 0.95) and LS-freeing along the directions the couplings "
            "allow (3->5, 3->16, 5->6, 5->16, ...), once a module is trained enough "
            "(sigma_B / sigma_max_B < 0.2). Every 10 episodes UCB-Boltzmann selection "
            "(f_UCB 2, tau_lsd = 20 exp(-0.004 N_eps)) picks the behavior of the next ones. "
            "Each space sN holds its DoF node sN_dof and a template behavior (sN_bf, _act, _q, "
            "_learner) "
            "that never runs: generated behaviors lsf_B<n>_... copy it. Scratch modules: "
            f"Q(lambda), gamma = lambda = 0.9, {sch['text']}; transferred ones tau0 0.1. "
            "Reward eq. 4.34; the robot starts standing; episodes end after 20 s."),
        "params": {
            "max_time": {"value": 20.0, "help": "Episode time limit in seconds (thesis: 20)."},
            "alpha0": {"value": 0.3, "help": "Initial step size of each behavior's Q(lambda)."},
            "tau0": {"value": sch["tau0"],
                     "help": "Initial Boltzmann temperature of a scratch behavior (section 6.6.2)."},
        },
        "run": {"episodes": 1000, "seed": 1},
        "nodes": nodes,
        "links": [{"from": a, "to": b} for a, b in L],
    }


def collect_graph():
    """Random motions in the 5-DoF configuration, fitted by the dynamics-based allocation."""
    return {
        "skygraph": 1,
        "name": "Dynamics-based allocation for 5-DoF (random motions)",
        "description": "Collects the data of the dynamics-based BF allocation (thesis section "
                       "2.3.3): the humanoid in the 5-DoF configuration makes random Grid3 "
                       "motions (target joint displacements of pi/12 for 0.1 s), and "
                       "DynamicsAllocation fits the NGnet dynamics model of eq. 2.9 by EM with "
                       "unit division and deletion over eq. 6.20's state, then writes its 202 "
                       "BFs to dynamics_bfs.json in the run directory. "
                       "graphs/humanoid/bfs/5dof_dyn.json is the output of this graph.",
        "params": {
            "episodes": {"value": 8, "help": "Episodes of random motion before EM runs."},
            "max_time": {"value": 10.0, "help": "Length of each random-motion episode (s)."},
        },
        "run": {"episodes": 8, "seed": 1},
        "nodes": [
            {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.005, "max_time": "$max_time"}},
            {"id": "robot", "type": "Humanoid"},
            {"id": "dof", "type": "HumanoidDoF", "params": {"dof": 5}},
            {"id": "act", "type": "GridActions", "params": {
                "n_grid": 3, "duration": 0.1, "controller": "target", "cp": selection(5, 5)}},
            {"id": "random", "type": "RandomActions"},
            {"id": "dyn", "type": "DynamicsAllocation", "params": {
                "units": 202, "episodes": "$episodes", "every": 1}},
        ],
        "links": [{"from": a, "to": b} for a, b in [
            ("loop.episode_start", "robot.episode_start"),
            ("loop.episode_start", "dyn.episode_start"),
            ("loop.episode_start", "random.next"),
            ("loop.control_step", "act.control_step"),
            ("loop.control_step", "robot.control_step"),
            ("loop.control_step", "dyn.control_step"),
            ("robot.state", "dof.whole_state"),
            ("act.command", "dof.command"),
            ("dof.whole_command", "robot.command"),
            ("dof.state", "act.state"),
            ("act.size", "random.size"),
            ("random.action", "act.execute"),
            ("random.action", "loop.action"),
            ("act.action_end", "random.next"),
            ("dof.state", "dyn.state"),
            ("act.command", "dyn.command"),
            ("robot.end", "loop.end_episode"),
            ("loop.episode_end", "dyn.episode_end"),
        ]],
    }


# Canvas positions: the robot, its DoF reduction and the BFs along the top, the task, the action
# space and the learner below them, so the dataflow reads left to right in the app.
LAYOUT = {
    "loop": (0, 0), "robot": (300, 0), "dof": (600, 0), "bf": (900, 0), "q": (1200, 0),
    "task": (300, 320), "act": (600, 320), "learner": (900, 320),
    "random": (300, 320), "dyn": (900, 0), "fqi": (1200, 320),
}


def position(node_id):
    """The canvas place of a node; LS fusion's spaces sN/... stand in a row each."""
    if node_id.startswith("s") and "_" in node_id:
        space, role = node_id.split("_")
        row = list(LSF_SPACES).index(int(space[1:]))
        col = ["dof", "bf", "act", "q", "learner"].index(role)
        return (col * 260, 640 + row * 220)
    return LAYOUT[node_id] if node_id != "lsf" else (600, 0)


def write(path, g):
    g["ui"] = {"nodes": {n["id"]: {"x": position(n["id"])[0], "y": position(n["id"])[1]}
                         for n in g["nodes"]}}
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(g, f, indent=2)
        f.write("\n")


def main():
    for cond in CONDITIONS:
        task = "crawling_4dof" if cond == "4dof_grid" else "crawling"
        methods = ["dcob", "wf_dcob", "grid3", "wf3"] + (["grid5", "wf5"] if cond in GRID5 else [])
        for m in methods:
            write(os.path.join(HERE, "crawl", f"{cond}_{m}.json"), graph(cond, m, task))
    write(os.path.join(HERE, "crawl", "3dof_grid_dcob_ch6.json"),
          graph("3dof_grid", "dcob", "crawling", "ch6"))
    for n_d, cond in CH6.items():
        write(os.path.join(HERE, "crawl_ch6", f"wf_dcob_{n_d}.json"),
              graph(cond, "wf_dcob", "crawling_4dof", "ch6", lying=False))
    write(os.path.join(HERE, "crawl_ch6", "dcob_3.json"),
          graph("3dof_grid", "dcob", "crawling_4dof", "ch6", lying=False))
    write(os.path.join(HERE, "crawl_ch6", "dcob_fqi_3.json"),
          graph("3dof_grid", "dcob", "crawling_4dof", "ch6", lying=False, fqi=True))
    write(os.path.join(HERE, "crawl_ch6", "lsf.json"), lsf_graph())
    for m in ["dcob", "wf_dcob", "grid3", "wf3", "grid5", "wf5"]:
        write(os.path.join(HERE, "turn", f"4dof_grid_{m}.json"), graph("4dof_grid", m, "turning"))
    write(os.path.join(HERE, "collect", "5dof_random.json"), collect_graph())


if __name__ == "__main__":
    main()
