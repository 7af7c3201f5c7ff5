"""Control laws written in Python on cohort's simulator (docs/controllers.md).

A controller is a function of a batch of observations -- the agents it controls, as numpy arrays
padded over neighbours, obstacles and bodies with masks -- that returns their nominal commands
(n, 3). Everything after it is cohort's, as for the built-in laws: the APF terms, (28), the
bound (1), the safety filter, the dynamics and every metric.
"""

from fnmatch import fnmatchcase

import numpy as np

from ._cohort import Scenario, _ControlledSimulation


def _groups(scenario, patterns):
    """Agent indices for each id pattern (fnmatch), in agent order; each agent in one group."""
    ids = scenario.ids
    groups, taken = [], {}
    for pattern in patterns:
        members = [i for i, name in enumerate(ids) if fnmatchcase(name, pattern)]
        if not members:
            raise ValueError(f"controller pattern {pattern!r} matches no agent (ids: {ids})")
        for i in members:
            if i in taken:
                raise ValueError(
                    f"agent {ids[i]!r} is matched by both {taken[i]!r} and {pattern!r}"
                )
            taken[i] = pattern
        groups.append(members)
    return groups


class ControlledSimulation:
    """A run where the agents matched by `controllers` ({id pattern: fn}) are decided in Python.

    fn(obs) gets a dict of arrays for its n agents at time obs["t"] (see docs/controllers.md for
    every key) and returns an (n, 3) array of nominal commands, m/s. The other agents run their
    scenario's law in C++. The same scenario gives the same bits on every run.
    """

    def __init__(self, scenario, controllers, threads=0):
        if isinstance(scenario, str):
            scenario = Scenario.load(scenario)
        self.scenario = scenario
        self.patterns = list(controllers)
        self.functions = [controllers[p] for p in self.patterns]
        self.groups = _groups(scenario, self.patterns)
        self._threads = threads
        self._sim = _ControlledSimulation(scenario, self.groups, threads)

    # -- the state ------------------------------------------------------------------------
    t = property(lambda self: self._sim.t)
    steps = property(lambda self: self._sim.steps)
    finished = property(lambda self: self._sim.finished)
    failed = property(lambda self: self._sim.failed)
    positions = property(lambda self: self._sim.positions)
    velocities = property(lambda self: self._sim.velocities)

    def summary(self):
        """The summary of summary.json (wall_time_s 0), with the scenario's expect: checked."""
        return self._sim.summary()

    def observations(self):
        """{pattern: that group's observation dict} at the current time."""
        return {p: self._sim.observe(g) for g, p in enumerate(self.patterns)}

    def act(self, actions):
        """Takes one step with {pattern: (n, 3) commands}; False once the run is over."""
        commands = [np.ascontiguousarray(actions[p], dtype=np.float64) for p in self.patterns]
        return self._sim.act(commands)

    # -- stepping with the controller functions ----------------------------------------------
    def step(self, n=1):
        """Up to n steps, each group's commands from its function."""
        for _ in range(n):
            if self.finished or self.failed:
                break
            obs = self.observations()
            self.act({p: f(obs[p]) for p, f in zip(self.patterns, self.functions)})

    def run(self):
        """Steps to the end and returns summary()."""
        while not (self.finished or self.failed):
            self.step(1)
        return self.summary()


class ParallelEnv:
    """The step-by-step API with the names Gymnasium and PettingZoo users know (no dependency).

    env = cohort.ParallelEnv("formation_containment_sine", agents=["L*", "F*"], reward=fn)
    observations, infos = env.reset(seed=3)
    while True:
        actions = {p: policy(observations[p]) for p in env.groups}
        observations, rewards, terminations, truncations, infos = env.step(actions)
        if all(terminations.values()) or all(truncations.values()):
            break

    Observations and actions are keyed by agent pattern, each batched over the group's agents.
    reward(group, observation, action, next_observation) -> (n,) (default zeros). A run ends in
    `truncations` when its duration is reached and in `terminations` when it stops for its own
    reason (goals reached, mission done, a failure); `infos[group]["summary"]` then holds the
    summary. The same seed gives the same bits.
    """

    def __init__(self, scenario, agents, reward=None, threads=0):
        self._source = scenario
        self.groups = [agents] if isinstance(agents, str) else list(agents)
        self._reward = reward
        self._threads = threads
        self._sim = None

    def _scenario(self, seed):
        src = self._source
        overrides = None if seed is None else {"seed": int(seed)}
        if isinstance(src, str):
            return Scenario.load(src, overrides)
        if seed is None:
            return src
        return Scenario.from_yaml(src.resolved_yaml(), src.source, overrides)

    def reset(self, seed=None, options=None):
        del options
        self._sim = ControlledSimulation(
            self._scenario(seed), {p: None for p in self.groups}, self._threads
        )
        obs = self._sim.observations()
        return obs, {p: {"t": self._sim.t} for p in self.groups}

    def step(self, actions):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        before = self._sim.observations()
        self._sim.act(actions)
        obs = self._sim.observations()
        rewards = {}
        for p in self.groups:
            n = len(obs[p]["index"])
            rewards[p] = (
                np.zeros(n)
                if self._reward is None
                else np.asarray(self._reward(p, before[p], actions[p], obs[p]), dtype=float)
            )
        done = self._sim.finished or self._sim.failed
        info = {"t": self._sim.t}
        summary = self._sim.summary() if done else None
        if summary is not None:
            info["summary"] = summary
        stopped = summary["stopped"] if summary is not None else None
        truncated = done and stopped == "duration"
        terminated = done and not truncated
        return (
            obs,
            rewards,
            {p: terminated for p in self.groups},
            {p: truncated for p in self.groups},
            {p: dict(info) for p in self.groups},
        )

    def summary(self):
        return self._sim.summary()
