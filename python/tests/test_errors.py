"""Errors of the C++ side arrive as Python exceptions with the library's message."""

import json
import subprocess

import pytest

import cohort

GOOD_AGENT = "  - {id: A, role: leader, control: goal, start: [0, 0], goal: [1, 0]}\n"


def test_bad_file_names_line_and_key_as_the_cli_does(cli, out_dir):
    path = out_dir / "bad.yaml"
    path.write_text("name: t\ndt: 0.01\nduration: 1\nagents:\n" + GOOD_AGENT +
                    "  - {id: B, role: follower, start: [1, 1],\n     radius: -1}\n")
    with pytest.raises(cohort.ScenarioError) as caught:
        cohort.Scenario.load(str(path))
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line) == (str(path), 7)
    assert e.key == "agents[1].radius"
    assert str(e).startswith(f"{path}:7:{e.column}: agents[1].radius: ")
    assert e.message and e.message in str(e)
    # The same words as `cohort validate`.
    done = subprocess.run([str(cli), "validate", str(path)], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.strip() == f"error: {e}"


def test_unknown_key_in_a_dict_points_at_its_line():
    d = {"name": "t", "durration": 1, "agents": [{"id": "A", "role": "leader", "control": "goal",
                                                  "start": [0, 0], "goal": [1, 0]}]}
    with pytest.raises(cohort.ScenarioError) as caught:
        cohort.Scenario.from_dict(d)
    e = caught.value
    assert e.file == "<dict>"
    assert e.key == "durration"
    assert e.line == 3  # {, "name", "durration" in the indented JSON text
    assert "duration" in e.message  # the nearest known key is suggested


def test_bad_override_names_the_set():
    with pytest.raises(cohort.ScenarioError) as caught:
        cohort.Scenario.load("formation_square", {"controller.k_f": -1})
    assert caught.value.key == "controller.k_f"
    assert "--set controller.k_f=-1" in str(caught.value)


def test_unknown_builtin_lists_the_names():
    with pytest.raises(cohort.ScenarioError) as caught:
        cohort.Scenario.load("no_such_scenario")
    assert "formation_square" in str(caught.value)


def test_compile_errors_arrive_too():
    # A formation follower that hears nobody breaks Assumption 2, found by compile(): the message
    # points at the follower's entry in the dict's text.
    d = {"name": "t", "agents": [
        {"id": "L", "role": "leader", "control": "none", "start": [0, 0]},
        {"id": "F", "role": "follower", "control": "formation", "offset": [1, 0], "start": [2, 0]}]}
    with pytest.raises(cohort.ScenarioError) as caught:
        cohort.Scenario.from_dict(d)
    e = caught.value
    assert "Assumption 2" in e.message and "no path from a leader or target to F" in e.message
    assert e.key == "agents[1] (id F).hears"
    text = json.dumps(d, indent=2).splitlines()
    assert text[e.line - 1].strip() == "{"  # the entry's opening line...
    assert '"id": "F"' in text[e.line]  # ...the one of agent F
    # With the assumption allowed, the same scenario loads.
    d["graph"] = {"allow": ["spanning_tree"]}
    assert cohort.Scenario.from_dict(d).ids == ["L", "F"]


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="shape"):
        cohort.formation_control([1, 2], [0, 0, 0], [[0, 0, 0]])
    with pytest.raises(ValueError, match="switching"):
        cohort.consensus_control([1, 0, 0], 1.0, 0.1, switching="sgn")
    with pytest.raises(TypeError):
        cohort.Scenario.load("formation_square", "seed=3")
