"""cohort.plot hands a run folder to the figure module, writing it first for a Simulation."""

import json
import sys
import types

import pytest

import cohort


def fake_figures(calls):
    module = types.ModuleType("cohort_figures")

    def make_figures(run_dir, out_dir=None):
        calls.append((run_dir, out_dir))
        with open(f"{run_dir}/summary.json") as f:
            name = json.load(f)["scenario"]
        return [f"{out_dir or run_dir}/{name}.png"]

    module.make_figures = make_figures
    return module


def test_plot_writes_the_run_then_calls_make_figures(monkeypatch, out_dir):
    calls = []
    monkeypatch.setitem(sys.modules, "cohort.cohort_figures", fake_figures(calls))
    sim = cohort.Simulation(cohort.Scenario.load("formation_square"))
    sim.run()
    paths = cohort.plot(sim, out=str(out_dir))
    assert paths == [f"{out_dir}/formation_square.png"]
    run_dir, figures_dir = calls[0]
    assert figures_dir == str(out_dir)
    for name in ("summary.json", "trajectory.csv", "metrics.csv", "scenario.resolved.yaml"):
        assert (out_dir / "run" / name).is_file(), name
    # A run folder goes straight through.
    assert cohort.plot(out_dir / "run") == [f"{out_dir}/run/formation_square.png"]
    assert calls[1] == (str(out_dir / "run"), None)


def test_plot_without_the_figure_module_says_so(monkeypatch, out_dir):
    monkeypatch.setitem(sys.modules, "cohort.cohort_figures", None)
    monkeypatch.setitem(sys.modules, "cohort_figures", None)
    sim = cohort.Simulation(cohort.Scenario.load("formation_square"))
    with pytest.raises(cohort.PlotUnavailableError, match="plot/cohort_figures.py"):
        cohort.plot(sim, out=str(out_dir / "nothing"))
    assert not (out_dir / "nothing").exists()  # checked before anything is written
    with pytest.raises(ImportError):
        cohort.plot(sim)


def test_plot_of_a_missing_folder(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "cohort.cohort_figures", fake_figures([]))
    with pytest.raises(FileNotFoundError):
        cohort.plot(tmp_path / "no_run")
