#!/usr/bin/env python3
"""Writes figure 5.1's graphs (section 5.5.1): the Simple and the MixFS model learning the 1-D
dynamics of eq. 5.10 on line. Run from this folder: python3 generate_graphs.py"""
import json

for kind, node in (("simple", "SimpleDynamics"), ("mixfs", "MixFSDynamics")):
    model = {"id": "model", "type": node, "params": {"alpha": "$alpha"}}
    links = [("loop.control_step", "test.control_step"), ("test.transition", "model.transition"),
             ("test.rms", "loop.reward"), ("test.end", "loop.end_episode"),
             ("model.model", "test.model"), ("bf.bfs", "test.bfs"),
             ("test.action_count", "model.action_count"), ("test.state", "bf.state")]
    links.append(("bf.size", "model.feature_count") if kind == "simple" else ("bf.bfs", "model.bfs"))
    if kind == "simple":
        links.append(("bf.bfs", "model.bfs"))
    g = {
        "skygraph": 1,
        "name": "Figure 5.1: the %s dynamics model on eq. 5.10" % ("Simple" if kind == "simple" else "MixFS"),
        "description": ("Section 5.5.1: a 1-D robot x' = max(min(1.2x + 0.5, 2), -1) with one action; x is drawn "
                        "from U[-2.5, 2.5], and the %s model learns phi(x') on line with alpha 0.1 over 5 NGnet BFs "
                        "(mu = -2..2, Sigma = 1/9). Each episode draws 10 samples; its return is the model's RMS "
                        "error over x = -2.5, -2.48, ..., 2.5, so episode e shows the error after N_smp = 10 (e + 1) "
                        "samples and 200 episodes span figure 5.1's N_smp = 10..2000." %
                        ("Simple (F_a of eq. 5.1)" if kind == "simple" else "MixFS (eqs. 5.7-5.8)")),
        "params": {"alpha": {"value": 0.1, "help": "Step size of the model (section 5.5.1: 0.1)."}},
        "run": {"episodes": 200, "seed": 1},
        "nodes": [
            {"id": "loop", "type": "EpisodeLoop", "params": {"dt": 0.01}},
            {"id": "test", "type": "Line1DModelTest", "params": {"samples": 10}},
            {"id": "bf", "type": "NGnet", "params": {"min": [-2.0], "max": [2.0], "counts": [5],
                                                      "inverse_variance": [9.0], "noise_center": 0.0,
                                                      "noise_inverse_variance": 0.0, "noise_inverse_covariance": 0.0}},
            model,
        ],
        "links": [{"from": a, "to": b} for a, b in links],
    }
    with open("fig5_1_%s.json" % kind, "w") as f:
        json.dump(g, f, indent=2)
        f.write("\n")
