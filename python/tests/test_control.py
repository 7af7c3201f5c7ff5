"""Control laws in Python (cohort.Simulation(controllers=...), cohort.ParallelEnv): the numpy
versions of (7)+(9) and (16)+(14) reproduce the C++ run; the step API is deterministic; bad
controllers are refused with a clear error."""

import importlib.util

import numpy as np
import pytest

import cohort
from conftest import SOURCE_DIR


def numpy_laws():
    path = SOURCE_DIR / "examples" / "python" / "numpy_laws.py"
    spec = importlib.util.spec_from_file_location("numpy_laws", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_numpy_laws_reproduce_formation_containment_sine():
    laws = numpy_laws()
    scenario = cohort.Scenario.load("formation_containment_sine")
    ours = cohort.Simulation(scenario, controllers={"L*": laws.formation, "F*": laws.containment})
    assert isinstance(ours, cohort.ControlledSimulation)
    theirs = cohort.Simulation(scenario)
    worst = 0.0
    while not ours.finished:
        ours.step()
        theirs.step()
        worst = max(worst, float(np.abs(ours.positions - theirs.positions).max()))
    assert ours.steps == theirs.steps == 3000
    assert worst <= 1e-9
    summary = ours.summary()
    assert summary["containment"]["followers_inside"] == 2
    assert summary["formation"]["final_error"] < 0.1


def test_a_python_law_goes_through_saturation():
    # A command far above u_max is cut to u_max by (1), as for any law.
    scenario = cohort.Scenario.load("formation_containment_sine")
    sim = cohort.Simulation(scenario, controllers={"F1": lambda obs: np.full((1, 3), 100.0)})
    before = sim.positions[scenario.ids.index("F1")]
    sim.step()
    moved = np.linalg.norm(sim.positions[scenario.ids.index("F1")] - before)
    assert moved == pytest.approx(2.5 * scenario.dt, rel=1e-12)  # u_max 2.5 m/s, planar


def test_observations_are_padded_with_masks():
    env = cohort.ParallelEnv("formation_containment_sine", agents=["L*", "F*"])
    obs, infos = env.reset(seed=1)
    leaders = obs["L*"]
    assert leaders["position"].shape == (4, 3)
    # L1 hears T and L4, L2 only L1: two columns, the second masked for L2.
    assert leaders["inbox_mask"].shape == (4, 2)
    assert leaders["inbox_mask"].tolist() == [[True, True], [True, False], [True, True],
                                              [True, False]]
    assert infos["L*"]["t"] == 0.0
    np.testing.assert_array_equal(leaders["offset"][0], [2.0, 2.0, 0.0])


def test_parallel_env_is_deterministic_for_a_seed():
    def reward(group, before, action, after):
        return -np.linalg.norm(after["position"] - before["position"], axis=1)

    def rollout(seed):
        env = cohort.ParallelEnv("formation_containment_sine", agents="F*", reward=reward)
        obs, _ = env.reset(seed=seed)
        total = 0.0
        for _ in range(200):
            action = {"F*": -0.5 * obs["F*"]["position"]}
            obs, rewards, terminations, truncations, infos = env.step(action)
            total += rewards["F*"].sum()
        return total, obs["F*"]["position"]

    a, pa = rollout(5)
    b, pb = rollout(5)
    c, _ = rollout(6)
    assert a == b and np.array_equal(pa, pb)
    assert a != c


def test_the_end_of_a_run_is_a_truncation_with_the_summary():
    env = cohort.ParallelEnv("formation_square", agents="F*")
    obs, _ = env.reset()
    while True:
        n = len(obs["F*"]["index"])
        obs, rewards, terminations, truncations, infos = env.step({"F*": np.zeros((n, 3))})
        if truncations["F*"] or terminations["F*"]:
            break
    assert truncations["F*"] and not terminations["F*"]
    assert infos["F*"]["summary"]["stopped"] == "duration"


def test_bad_controllers_are_refused():
    scenario = cohort.Scenario.load("formation_containment_sine")
    with pytest.raises(ValueError, match="matches no agent"):
        cohort.Simulation(scenario, controllers={"X*": lambda o: o})
    with pytest.raises(ValueError, match="matched by both"):
        cohort.Simulation(scenario, controllers={"F*": None, "F1": None})
    sim = cohort.Simulation(scenario, controllers={"F*": lambda o: np.zeros((3, 3))})
    with pytest.raises(ValueError, match=r"commands must be \(2, 3\)"):
        sim.step()
    sim = cohort.Simulation(scenario, controllers={"F*": lambda o: np.full((2, 3), np.nan)})
    with pytest.raises(ValueError, match="not finite"):
        sim.step()


def test_the_benchmark_prints_one_json_object(capsys):
    path = SOURCE_DIR / "examples" / "python" / "bench_controllers.py"
    spec = importlib.util.spec_from_file_location("bench_controllers", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    bench.main(["--agents", "100", "--steps", "5", "--warmup", "1"])
    import json

    result = json.loads(capsys.readouterr().out)
    assert result["agents"] == 100 and result["python_agents"] == 90 and result["steps"] == 5
    assert result["agent_steps_per_s"] == pytest.approx(100 * 5 / result["wall_s"])
