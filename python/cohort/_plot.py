"""cohort.plot: the figures of a run, drawn by the figure script (plot/cohort_figures.py).

The figure script is its own module, `cohort_figures`, with make_figures(run_dir, out_dir=None)
returning the paths it wrote. The build copies it into this package when the source tree has it;
a `cohort_figures` module anywhere on sys.path serves too.
"""

import importlib
import os
import tempfile


class PlotUnavailableError(ImportError):
    """The figure module cohort_figures is not installed with this package nor importable."""


def _figure_module():
    for name in (__package__ + ".cohort_figures", "cohort_figures"):
        try:
            return importlib.import_module(name)
        except ModuleNotFoundError as e:
            # Only "the module itself is missing" means unavailable; an import error inside the
            # figure script is a real error and propagates.
            if e.name not in (name, __package__ + ".cohort_figures", "cohort_figures"):
                raise
    raise PlotUnavailableError(
        "cohort.plot needs the figure module cohort_figures (plot/cohort_figures.py in the "
        "source tree), which is neither part of this cohort package nor on sys.path: rebuild "
        "after adding plot/cohort_figures.py, or put its folder on sys.path"
    )


def _published(paths, staging, target):
    """The paths make_figures returned in the staging folder, as they are in the target."""
    prefix = os.path.join(staging.dir, "")
    return [os.path.join(target, p[len(prefix):]) if p.startswith(prefix) else p for p in paths]


def plot(run_or_sim, out=None):
    """Draws the figures of a run and returns the paths of the files written.

    run_or_sim: a run folder (what `cohort run` or Simulation.write writes: summary.json,
    trajectory.csv, metrics.csv, scenario.resolved.yaml) or a Simulation. out: the folder for
    the figures (None = the run folder). Given a Simulation, its run folder is first written with
    Simulation.write (the library's RunWriter) to `out/run`, or to a new temporary folder when out
    is None. The figures reach their folder by the rules of `cohort plot` (docs/ARCHITECTURE.md,
    "The run folder"): out must not exist, be empty, or hold an earlier cohort output; they are
    made in a staging folder and added to the folder's manifest, never written over files cohort
    did not write (cohort.OutputError, before anything is drawn).

    Raises PlotUnavailableError (an ImportError) when the figure module is not available; it is
    checked before anything is written.
    """
    figures = _figure_module()
    from ._cohort import Simulation, _OutputStaging

    if isinstance(run_or_sim, Simulation):
        if out is None:
            run_dir = tempfile.mkdtemp(prefix="cohort-run-")
            run_or_sim.write(run_dir)
        else:
            target = os.fspath(out)
            staging = _OutputStaging(target)  # checks `out` before anything is written
            run_dir = os.path.join(staging.dir, "run")
            run_or_sim.write(run_dir)
            written = figures.make_figures(run_dir, out_dir=staging.dir)
            staging.publish("plot", carry_listed=False)  # replaces an earlier plot's run and figures
            return _published(list(written), staging, target)
    else:
        run_dir = os.fspath(run_or_sim)
        if not os.path.isdir(run_dir):
            raise FileNotFoundError(f"cohort.plot: no run folder {run_dir}")
    target = run_dir if out is None else os.fspath(out)
    staging = _OutputStaging(target)
    written = figures.make_figures(run_dir, out_dir=staging.dir)
    staging.publish("plot", carry_listed=True)  # the run's own files stay listed
    return _published(list(written), staging, target)
