"""A run from Python is the run of the CLI: the same summary.json, trajectory and metrics."""

import json

import numpy as np
import pytest

import cohort
from conftest import read_metrics, read_trajectory, same_bits

# One scenario per part of the summary: formation-containment with a moving target, APF between
# agents and obstacles, faults and reconfiguration.
SCENARIOS = ["formation_containment_sine", "apf_single_agent", "reconfiguration"]


def without_wall_time(summary):
    s = dict(summary)
    del s["wall_time_s"]
    return s


@pytest.mark.parametrize("name", SCENARIOS)
def test_run_equals_cli_summary_trajectory_and_metrics(name, run_cli):
    out = run_cli(name)
    sim = cohort.Simulation(cohort.Scenario.load(name))
    summary = sim.run()

    with open(out / "summary.json") as f:
        expected = json.load(f)
    assert list(summary.keys()) == list(expected.keys())
    assert without_wall_time(summary) == without_wall_time(expected)
    assert summary["wall_time_s"] > 0

    cli_traj = read_trajectory(out / "trajectory.csv")
    traj = sim.trajectory()
    assert traj["ids"] == cli_traj["ids"] == sim.ids
    assert traj["roles"] == cli_traj["roles"] == sim.roles
    assert traj["kinds"] == cli_traj["kinds"]
    assert same_bits(traj["t"], cli_traj["t"])
    assert same_bits(traj["positions"], cli_traj["positions"])
    assert same_bits(traj["velocities"], cli_traj["velocities"])
    assert same_bits(traj["yaw"], cli_traj["yaw"])
    assert same_bits(sim.positions, cli_traj["positions"][-1])
    assert same_bits(sim.velocities, cli_traj["velocities"][-1])

    cli_metrics = read_metrics(out / "metrics.csv")
    metrics = sim.metrics()
    assert list(metrics.keys()) == list(cli_metrics.keys())
    for column, values in cli_metrics.items():
        assert same_bits(metrics[column], values), column
    assert metrics["followers_inside"].dtype == np.int64


def test_overrides_are_the_cli_set(run_cli):
    sets = {"seed": 7, "controller.k_f": 2.5, "controller.switching": "tanh"}
    out = run_cli("formation_containment_sine",
                  sets=[f"{k}={v}" for k, v in sets.items()])
    summary = cohort.Simulation(cohort.Scenario.load("formation_containment_sine", sets)).run()
    with open(out / "summary.json") as f:
        expected = json.load(f)
    assert without_wall_time(summary) == without_wall_time(expected)
    assert summary["seed"] == 7
    # A list of "KEY=VALUE" strings, as on the command line, is the same scenario.
    again = cohort.Scenario.load("formation_containment_sine", [f"{k}={v}" for k, v in sets.items()])
    assert again.resolved_yaml() == cohort.Scenario.load("formation_containment_sine",
                                                         sets).resolved_yaml()


def test_write_gives_the_cli_files(run_cli, out_dir):
    name = "formation_containment_sine"
    cli_out = run_cli(name)
    sim = cohort.Simulation(cohort.Scenario.load(name))
    summary = sim.run()
    sim.write(str(out_dir / "py"))
    for file in ("trajectory.csv", "metrics.csv", "scenario.resolved.yaml"):
        assert (out_dir / "py" / file).read_bytes() == (cli_out / file).read_bytes(), file
    with open(out_dir / "py" / "summary.json") as f:
        written = json.load(f)
    assert written == summary


def test_stepping_in_pieces_is_one_run():
    scenario = cohort.Scenario.load("formation_containment_sine")
    whole = cohort.Simulation(scenario)
    whole.run()
    pieces = cohort.Simulation(scenario, threads=1)
    assert pieces.t == 0.0 and pieces.steps == 0
    pieces.step()
    pieces.step(99)
    assert pieces.steps == 100
    assert pieces.t == pytest.approx(1.0)
    pieces.step(10**9)  # stops at the end
    assert pieces.finished and pieces.steps == scenario.steps
    assert without_wall_time(pieces.summary()) == without_wall_time(whole.summary())
    assert same_bits(pieces.trajectory()["positions"], whole.trajectory()["positions"])
    pieces.step(5)
    assert pieces.steps == scenario.steps


def test_positions_are_copies():
    sim = cohort.Simulation(cohort.Scenario.load("formation_containment_sine"))
    before = sim.positions
    assert before.shape == (7, 3) and before.dtype == np.float64
    kept = before.copy()
    before[:] = 1e9  # writing into the copy changes nothing in the simulation
    sim.step(10)
    assert same_bits(before, np.full((7, 3), 1e9))
    assert not same_bits(sim.positions, kept)
    assert same_bits(sim.trajectory()["positions"][0], kept)


def test_from_dict_followers_settle_at_the_centroid_of_their_leaders():
    # Report Sim 2: a follower that hears three static leaders only converges to their centroid.
    leaders = [[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]]
    d = {
        "name": "centroid",
        "duration": 20,
        "controller": {"k_c": 2.0, "mu": 0.05, "switching": "saturation"},
        "agents": [
            {"id": f"L{k}", "role": "leader", "control": "none", "start": p}
            for k, p in enumerate(leaders)
        ] + [{"id": "F", "role": "follower", "start": np.array([3.0, 2.5]), "hears": ["L0", "L1", "L2"]}],
    }
    scenario = cohort.Scenario.from_dict(d)
    assert scenario.ids == ["L0", "L1", "L2", "F"]
    sim = cohort.Simulation(scenario)
    summary = sim.run()
    centroid = np.mean(leaders, axis=0)
    assert np.allclose(sim.positions[3, :2], centroid, atol=1e-3)
    assert summary["containment"]["followers_inside"] == 1
    assert summary["containment"]["per_follower"][0]["centroid_distance"] < 1e-3


def test_trajectory_yaw_is_the_unicycle_heading(cli, out_dir):
    # A unicycle's yaw is its heading (trajectory.csv's column, bit for bit); NaN for the single
    # integrator. Its controlled point sits the lookahead ahead of the axle along that heading,
    # and the axle moves only along it.
    d = {
        "name": "yaw",
        "duration": 4,
        "kinds": {"car": {"radius": 0.2, "dynamics": {"type": "unicycle", "lookahead": 0.3}}},
        "agents": [
            {"id": "L", "role": "leader", "control": "path", "start": [0, 0],
             "motion": {"type": "velocity", "velocity": [0.3, 0.0]}},
            {"id": "C", "role": "follower", "kind": "car", "control": "formation",
             "offset": [-1, 1], "hears": ["L"], "start": [-3, 2], "heading": -2.0},
        ],
    }
    sim = cohort.Simulation(cohort.Scenario.from_dict(d))
    sim.run()
    traj = sim.trajectory()
    assert traj["yaw"].shape == traj["t"].shape + (2,)
    assert np.isnan(traj["yaw"][:, 0]).all()
    yaw = traj["yaw"][:, 1]
    assert yaw[0] == -2.0 and abs(yaw[-1] - yaw[0]) > 0.5
    p = traj["positions"][:, 1, :2]
    axle = p - 0.3 * np.stack([np.cos(yaw), np.sin(yaw)], axis=1)
    step = np.diff(axle, axis=0)
    sideways = step[:, 0] * np.sin(yaw[:-1]) - step[:, 1] * np.cos(yaw[:-1])
    assert np.abs(sideways).max() < 1e-12
    sim.write(str(out_dir / "yaw"))
    cli_traj = read_trajectory(out_dir / "yaw" / "trajectory.csv")
    assert same_bits(traj["yaw"], cli_traj["yaw"])


def test_thread_count_changes_nothing():
    scenario = cohort.Scenario.load("apf_reciprocal")
    one = cohort.Simulation(scenario, threads=1)
    two = cohort.Simulation(scenario, threads=2)
    assert without_wall_time(one.run()) == without_wall_time(two.run())


def test_builtin_scenarios_all_load():
    names = cohort.builtin_scenarios()
    assert "formation_containment_sine" in names
    assert list(names) == sorted(names)
    for name, description in names.items():
        assert not description.startswith("(does not load")
        assert cohort.Scenario.load(name).name == name


def test_write_says_how_the_run_ended_and_keeps_other_files(out_dir):
    sim = cohort.Simulation(cohort.Scenario.load("formation_square"))
    sim.step(10)
    summary = sim.summary()
    assert (summary["status"], summary["stopped"], summary["stopped_at"]) == (
        "interrupted", "signal", pytest.approx(0.1))
    assert summary["reason"] == "stopped before its end"
    sim.write(str(out_dir / "part"))
    with open(out_dir / "part" / "summary.json") as f:
        assert json.load(f)["status"] == "interrupted"
    with open(out_dir / "part" / "metrics.csv") as f:
        assert len(f.readlines()) == 1 + 11  # the header, t = 0 and ten steps
    with open(out_dir / "part" / ".cohort-run.json") as f:
        manifest = json.load(f)
    assert (manifest["command"], manifest["status"]) == ("python", "interrupted")
    # Run to the end, written over the earlier run: a file cohort did not write stays.
    (out_dir / "part" / "notes.txt").write_text("mine")
    assert sim.run()["status"] == "completed"
    sim.write(str(out_dir / "part"))
    with open(out_dir / "part" / "summary.json") as f:
        assert json.load(f)["stopped"] == "duration"
    assert (out_dir / "part" / "notes.txt").read_text() == "mine"
    # A folder cohort did not write is refused, untouched.
    (out_dir / "theirs").mkdir(exist_ok=True)
    (out_dir / "theirs" / "keep.txt").write_text("x")
    with pytest.raises(cohort.OutputError, match="no cohort run wrote"):
        sim.write(str(out_dir / "theirs"))
    assert [p.name for p in (out_dir / "theirs").iterdir()] == ["keep.txt"]
    with pytest.raises(FileExistsError):
        sim.write(str(out_dir / "part" / "notes.txt"))


@pytest.mark.parametrize("format", ["csv", "hdf5"])
def test_written_run_reads_back_as_the_simulation_has_it(format, out_dir):
    # cohort.trajectory / cohort.metrics read either format into Simulation's own dicts.
    pytest.importorskip("h5py")
    sim = cohort.Simulation(cohort.Scenario.load("formation_containment_sine"))
    sim.run()
    sim.write(str(out_dir / format), format=format, compression=1)
    files = {p.name for p in (out_dir / format).iterdir()}
    assert ("run.h5" in files) == (format == "hdf5")
    assert ("trajectory.csv" in files) == (format == "csv")
    got, want = cohort.trajectory(out_dir / format), sim.trajectory()
    assert list(got) == list(want)
    for key in ("t", "positions", "velocities", "yaw"):
        assert got[key].shape == want[key].shape, key
        np.testing.assert_array_equal(got[key], want[key] + 0.0, err_msg=key)  # -0 is written 0
    assert (got["ids"], got["roles"], got["kinds"]) == (want["ids"], want["roles"], want["kinds"])
    got, want = cohort.metrics(out_dir / format), sim.metrics()
    assert list(got) == list(want)
    for key in want:
        assert got[key].dtype == want[key].dtype, key
        np.testing.assert_array_equal(got[key], want[key], err_msg=key)
    # A Simulation itself is read too.
    np.testing.assert_array_equal(cohort.trajectory(sim)["positions"],
                                  sim.trajectory()["positions"])


def test_write_refuses_an_unknown_format(out_dir):
    sim = cohort.Simulation(cohort.Scenario.load("formation_square"))
    with pytest.raises(ValueError, match="csv"):
        sim.write(str(out_dir / "x"), format="parquet")
    with pytest.raises(ValueError, match="deflate"):
        sim.write(str(out_dir / "x"), format="hdf5", compression=12)
    assert not (out_dir / "x").exists()
