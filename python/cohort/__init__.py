"""cohort from Python: scenarios, the simulator and the controllers of the C++ library.

    import cohort
    sim = cohort.Simulation(cohort.Scenario.load("formation_containment_sine"))
    summary = sim.run()              # the dict summary.json holds
    m = sim.metrics()                # metrics.csv columns as numpy arrays
    traj = sim.trajectory()          # positions (frames, agents, 3), ...
    sim.write("out/run", format="hdf5")   # the run folder, with run.h5 (or "csv", "both")
    traj = cohort.trajectory("out/run")   # the same dict read back from run.h5 or the CSV
    study = cohort.sweep("formation_hexagon", seeds=20, grid={"controller.k_f": [1, 2, 4]})

Everything runs in the compiled extension cohort._cohort (the library itself); this file only
re-exports it and adds plot(), sweep() (locally or on a Dask cluster), and trajectory() and
metrics(), which read a run folder in either format. See docs/python.md
and docs/sweeps.md.
"""

from ._cohort import (
    OutputError,
    Scenario,
    ScenarioError,
    agent_effective_distance,
    apf_force,
    apf_potential,
    apf_repulsion,
    builtin_scenarios,
    consensus_control,
    containment_control,
    containment_error,
    formation_control,
    formation_error,
    obstacle_effective_distance,
    switching_term,
)
from ._cohort import Simulation as _Simulation
from ._control import ControlledSimulation, ParallelEnv
from ._plot import PlotUnavailableError, plot
from ._results import metrics, trajectory
from ._sweep import SweepResult, sweep

__version__ = "0.1.0"


class Simulation(_Simulation):
    """A run of a scenario (docs/python.md). With controllers={"F*": fn, ...} the matched agents
    are decided by Python functions instead and this returns a ControlledSimulation
    (docs/controllers.md)."""

    def __new__(cls, scenario, *args, controllers=None, **kwargs):
        if controllers:
            return ControlledSimulation(scenario, controllers, kwargs.get("threads", 0))
        return super().__new__(cls)

    def __init__(self, scenario, *args, controllers=None, **kwargs):
        del controllers
        super().__init__(scenario, *args, **kwargs)


__all__ = [
    "ControlledSimulation",
    "OutputError",
    "ParallelEnv",
    "PlotUnavailableError",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SweepResult",
    "agent_effective_distance",
    "apf_force",
    "apf_potential",
    "apf_repulsion",
    "builtin_scenarios",
    "consensus_control",
    "containment_control",
    "containment_error",
    "formation_control",
    "formation_error",
    "metrics",
    "obstacle_effective_distance",
    "plot",
    "sweep",
    "switching_term",
    "trajectory",
]
