"""The report's laws written in numpy, run on cohort's simulator through cohort.Simulation's
controllers (docs/controllers.md): (7)/(15) + (9) for the leaders and (16) + (14) for the
followers of formation_containment_sine. They reproduce the C++ run's trajectory (the test
python/tests/test_control.py checks 1e-9 m; the sums run in the C++ order, so it is bit for bit).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/numpy_laws.py
"""

import numpy as np

import cohort

ROLE_TARGET = 0  # obs["inbox_role"]: 0 target, 1 leader, 2 follower
CONTROL_CONTAINMENT = 1  # obs["inbox_control"]: the sender's law (ControlLaw order)


def formation(obs):
    """(7)/(15): xi_i = sum_j ((p_i - h_i) - (p_j - h_j)) over the neighbours that hold a slot
    or are references (h = 0); (9): u = -k_f xi - gamma sgn(xi)."""
    g = obs["gains"]
    own = obs["position"] - obs["offset"]  # (n, 3)
    counts = obs["inbox_mask"] & (obs["inbox_control"] != CONTROL_CONTAINMENT)  # (n, K)
    xi = np.zeros_like(own)
    for k in range(counts.shape[1]):  # neighbour by neighbour, the order of the C++ sum
        term = own - (obs["inbox_position"][:, k] - obs["inbox_offset"][:, k])
        xi = xi + np.where(counts[:, k, None], term, 0.0)
    return -g["k_f"] * xi - g["gamma"] * np.sign(xi)


def containment(obs):
    """(16): zeta_i = sum_j (p_i - p_j) over leaders and followers; (14): u = -k_c zeta - mu sgn."""
    g = obs["gains"]
    p = obs["position"]
    counts = obs["inbox_mask"] & (obs["inbox_role"] != ROLE_TARGET)
    zeta = np.zeros_like(p)
    for k in range(counts.shape[1]):
        zeta = zeta + np.where(counts[:, k, None], p - obs["inbox_position"][:, k], 0.0)
    return -g["k_c"] * zeta - g["mu"] * np.sign(zeta)


def main():
    scenario = cohort.Scenario.load("formation_containment_sine")
    ours = cohort.Simulation(scenario, controllers={"L*": formation, "F*": containment})
    theirs = cohort.Simulation(scenario)
    worst = 0.0
    while not ours.finished:
        ours.step()
        theirs.step()
        worst = max(worst, float(np.abs(ours.positions - theirs.positions).max()))
    print(f"{ours.steps} steps; largest position difference from the C++ laws: {worst:.3g} m")
    print("expectations:", ours.summary()["expect"])


if __name__ == "__main__":
    main()
