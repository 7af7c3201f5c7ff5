"""Per-step overhead of a Python law: a numpy-vectorised policy deciding every leader and
follower of the scale scene (10 agents per swarm: 1 virtual target in C++, 4 leaders, 5
followers), through cohort.Simulation(controllers=...). Prints one JSON object.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/bench_controllers.py --agents 1000
"""

import argparse
import json
import sys
import time

import numpy as np

import cohort


def policy(obs):
    """(16)+(14)-shaped and vectorised: every neighbour at once, no Python loop over agents."""
    g = obs["gains"]
    diff = obs["position"][:, None, :] - obs["inbox_position"]  # (n, K, 3)
    zeta = np.where(obs["inbox_mask"][:, :, None], diff, 0.0).sum(axis=1)
    return -g["k_c"] * zeta - g["mu"] * np.tanh(zeta / g["boundary_layer"])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agents", type=int, default=1000, help="about this many (10 per swarm)")
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--warmup", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args(argv)
    swarms = max(1, args.agents // 10)
    scenario = cohort.Scenario.load("scale_swarms", {"generate.swarms": swarms, "duration": 1e4})
    sim = cohort.Simulation(scenario, controllers={"s*.L*": policy, "s*.F*": policy},
                            threads=args.threads)
    controlled = sum(len(g) for g in sim.groups)
    sim.step(args.warmup)
    start = time.perf_counter()
    sim.step(args.steps)
    wall = time.perf_counter() - start
    result = {
        "benchmark": "python_controllers",
        "agents": scenario.agent_count,
        "python_agents": controlled,
        "steps": args.steps,
        "threads": args.threads,
        "wall_s": wall,
        "agent_steps_per_s": scenario.agent_count * args.steps / wall,
        "python_agent_steps_per_s": controlled * args.steps / wall,
    }
    json.dump(result, sys.stdout)
    print()


if __name__ == "__main__":
    main()
