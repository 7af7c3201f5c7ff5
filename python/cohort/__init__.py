"""cohort from Python: scenarios, the simulator and the controllers of the C++ library.

    import cohort
    sim = cohort.Simulation(cohort.Scenario.load("formation_containment_sine"))
    summary = sim.run()              # the dict summary.json holds
    m = sim.metrics()                # metrics.csv columns as numpy arrays
    traj = sim.trajectory()          # positions (frames, agents, 3), ...
    study = cohort.sweep("formation_hexagon", seeds=20, grid={"controller.k_f": [1, 2, 4]})

Everything runs in the compiled extension cohort._cohort (the library itself); this file only
re-exports it and adds plot() and sweep() (locally or on a Dask cluster). See docs/python.md
and docs/sweeps.md.
"""

from ._cohort import (
    OutputError,
    Scenario,
    ScenarioError,
    Simulation,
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
from ._plot import PlotUnavailableError, plot
from ._sweep import SweepResult, sweep

__version__ = "0.1.0"

__all__ = [
    "OutputError",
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
    "obstacle_effective_distance",
    "plot",
    "sweep",
    "switching_term",
]
