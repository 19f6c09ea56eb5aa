#!/usr/bin/env python3
"""Writes the chapter 5 Maze2D graphs (section 5.5.2) and their reward-source files.

q0.json           Q(0)-learning: Dyna-MG with N_pln = 0 (no models).
dyna_simple.json  Dyna-MG (Simple): the feature-space model F_a of eq. 5.1.
dyna_mixfs.json   Dyna-MG (MixFS); with reuse_file, Dyna-MG (MixFS, reuse) of section 5.4.1.
sources/goal.json, sources/goal_out.json: GOAL_RWD_SRC and GOAL_OUT_RWD_SRC (section 5.5.2).
models/mixfs_open_plane.json is written by a run (README: how).

Run from this folder: python3 generate_graphs.py
"""
import json

GOAL = [0.75, 0.0]  # every shipped layout's goal (../../../sims/maze2d)

PARAMS = {
    "layout": {"value": 3, "help": "SkyAI MapKind: 3 is the easy maze of figure 5.2, 1 the hard maze of figure 5.3 (README: how they were chosen)."},
    "tau": {"value": 0.01, "help": "Boltzmann temperature, constant (section 5.5.2: 0.01 in the easy maze, 0.04 in the hard one)."},
    "alpha": {"value": 0.1, "help": "The step size of algorithm 3 for Q, the models and planning (section 5.5.2)."},
    "max_time": {"value": 12.0, "help": "Episode time limit in seconds (section 2.4.1)."},
    "lambda": {"value": 0.0, "help": "The learner's lambda: 0 is algorithm 3's Q(0); 0.9 is Dyna-MG with Peng's Q(lambda), as chapter 6's LS-planning uses it."},
    "open_plane": {"value": False, "help": "No walls: the plane the reused model is learned on (section 5.4.1)."},
}
MODEL_PARAMS = {
    "n_pln": {"value": 5, "help": "N_pln, the planning depth (section 5.5.2); 0 is Q(0)-learning."},
    "reward_sources": {"value": "", "help": "Reward-source file: \"\" (NO_RWD_SRC), \"sources/goal.json\" (GOAL_RWD_SRC) or \"sources/goal_out.json\" (GOAL_OUT_RWD_SRC)."},
    "save_model": {"value": "", "help": "If set, the dynamics model is written to this file in the run directory every 100 episodes."},
    "terminal_model": {"value": "observed", "help": "What the models learn from the transition that ends an episode: \"observed\" phi(x') (algorithm 3 as written, SkyAI) or \"zero\" (nothing follows a terminal state; README: measured)."},
}


def base_nodes():
    return [
        {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.01}},
        {"id": "maze", "type": "Maze2D", "params": {"layout": "$layout", "max_time": "$max_time", "windless": True, "open_plane": "$open_plane"}},
        {"id": "bf", "type": "NGnet"},
        {"id": "moves", "type": "RadialActions", "params": {"directions": 4, "u_max": 0.03, "duration": 0.1}},
        {"id": "q", "type": "LinearQ"},
        {"id": "learner", "type": "QLambda", "params": {
            "gamma": 0.9, "lambda": "$lambda", "alpha0": "$alpha", "alpha_decay": 0.0,
            "tau0": "$tau", "tau_decay": 0.0, "trace": "accumulating"}},
    ]


def base_links():
    pairs = [
        ("loop.episode_start", "maze.episode_start"), ("loop.episode_start", "learner.episode_start"),
        ("loop.control_step", "moves.control_step"), ("loop.control_step", "maze.control_step"),
        ("moves.command", "maze.command"), ("maze.state", "bf.state"),
        ("bf.features", "learner.features"), ("bf.size", "q.feature_count"), ("q.avf", "learner.avf"),
        ("moves.size", "q.action_count"), ("learner.action", "moves.execute"),
        ("learner.action", "loop.action"), ("moves.action_end", "learner.action_end"),
        ("maze.reward", "learner.reward"), ("maze.reward", "loop.reward"),
        ("maze.end", "loop.end_episode"), ("loop.episode_end", "learner.episode_end"),
    ]
    return [{"from": a, "to": b} for a, b in pairs]


def dyna(kind):
    nodes = base_nodes()
    model = {"id": "dynamics", "type": "SimpleDynamics" if kind == "simple" else "MixFSDynamics",
             "params": {"alpha": "$alpha", "save_model": "$save_model"}}
    if kind == "mixfs":
        model["params"]["reuse_file"] = "$reuse_file"
    nodes += [model,
              {"id": "reward_model", "type": "RewardModel", "params": {"alpha": "$alpha", "reward_sources": "$reward_sources"}},
              {"id": "planner", "type": "DynaMG", "params": {"gamma": 0.9, "alpha": "$alpha", "n_pln": "$n_pln", "th1": 0.2, "th2": 0.3, "terminal_model": "$terminal_model"}}]
    links = base_links()
    pairs = [("moves.size", "dynamics.action_count"), ("moves.size", "reward_model.action_count"),
             ("bf.bfs", "reward_model.bfs"), ("q.avf", "planner.avf"),
             ("dynamics.model", "planner.dynamics"), ("reward_model.model", "planner.reward_model"),
             ("maze.state", "planner.state"), ("loop.episode_start", "planner.episode_start"),
             ("learner.transition", "planner.transition"),
             ("planner.model_update", "dynamics.transition"), ("planner.model_update", "reward_model.transition"),
             ("loop.episode_end", "dynamics.episode_end")]
    pairs.append(("bf.size", "dynamics.feature_count") if kind == "simple" else ("bf.bfs", "dynamics.bfs"))
    links += [{"from": a, "to": b} for a, b in pairs]
    return nodes, links


def graph(name, description, nodes, links, params):
    return {"skygraph": 1, "name": name, "description": description, "params": params,
            "run": {"episodes": 500, "seed": 1}, "nodes": nodes, "links": links}


def write(path, g):
    with open(path, "w") as f:
        json.dump(g, f, indent=2)
        f.write("\n")


common = ("The windless Maze2D of section 5.5.2: four moves up/left/down/right (0.03 per step for "
          "0.1 s), 64 BFs on a noisy 8x8 grid, gamma 0.9, alpha 0.1, Boltzmann selection at a "
          "constant temperature.")
write("q0.json", graph("Maze2D: Q(0)-learning (chapter 5)",
                       common + " Q(0)-learning, the baseline of figures 5.2 and 5.3: algorithm 3 with N_pln = 0.",
                       base_nodes(), base_links(), PARAMS))
n, l = dyna("simple")
write("dyna_simple.json", graph("Maze2D: Dyna-MG (Simple)",
                                common + " Dyna-MG (algorithm 3) with the Simple dynamics model F_a of eq. 5.1 and the reward model of eq. 5.2, planning by MG prioritized sweeping (N_pln 5, Th_1 0.2, Th_2 0.3).",
                                n, l, {**PARAMS, **MODEL_PARAMS}))
n, l = dyna("mixfs")
write("dyna_mixfs.json", graph("Maze2D: Dyna-MG (MixFS)",
                               common + " Dyna-MG with the MixFS dynamics model (eqs. 5.7-5.8, algorithm 4). With reuse_file = \"models/mixfs_open_plane.json\" it is Dyna-MG (MixFS, reuse): A_a and d_a come from a model learned on the plane without walls (section 5.4.1).",
                               n, l, {**PARAMS, **MODEL_PARAMS,
                                      "reuse_file": {"value": "", "help": "A saved MixFS model whose A_a and d_a are reused (section 5.4.1); \"\": learn from scratch."}}))

write("sources/goal.json", {"skygraph_reward_sources": 1, "sources": [{"x": GOAL, "reward": 1.0}]})
# GOAL_OUT_RWD_SRC: the goal and -0.5 on the border at +-1.25, every 0.25 (section 5.5.2 lists
# (-1.25, -1.25), (-1, -1.25), (-0.75, -1.25), ...).
steps = [-1.25 + 0.25 * i for i in range(11)]
border = [[s, -1.25] for s in steps] + [[1.25, s] for s in steps[1:]] + \
         [[s, 1.25] for s in reversed(steps[:-1])] + [[-1.25, s] for s in reversed(steps[1:-1])]
write("sources/goal_out.json", {"skygraph_reward_sources": 1, "sources":
                                [{"x": GOAL, "reward": 1.0}] + [{"x": p, "reward": -0.5} for p in border]})
