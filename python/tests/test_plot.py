"""cohort.plot hands a run folder to the figure module, writing it first for a Simulation."""

import json
import os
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
    out = out_dir / "figs"
    paths = cohort.plot(sim, out=str(out))
    assert paths == [f"{out}/formation_square.png"]
    # The figures are made in a staging folder beside `out`, then moved in.
    run_dir, figures_dir = calls[0]
    assert os.path.dirname(figures_dir) == str(out_dir) and figures_dir != str(out)
    for name in ("summary.json", "trajectory.csv", "metrics.csv", "scenario.resolved.yaml"):
        assert (out / "run" / name).is_file(), name
    with open(out / ".cohort-run.json") as f:
        assert json.load(f)["files"] == ["run"]  # the fake wrote no figure files
    # A run folder is read where it is; the figures are staged beside it.
    assert cohort.plot(out / "run") == [f"{out}/run/formation_square.png"]
    assert calls[1][0] == str(out / "run") and os.path.dirname(calls[1][1]) == str(out)
    # A folder cohort did not write is refused before anything is drawn.
    (out_dir / "mine").mkdir(exist_ok=True)
    (out_dir / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(cohort.OutputError, match="no cohort run wrote"):
        cohort.plot(sim, out=str(out_dir / "mine"))
    assert len(calls) == 2
    assert sorted(p.name for p in (out_dir / "mine").iterdir()) == ["notes.txt"]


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
