"""The standalone controllers give the C++ values: those tests/unit asserts by hand, and the bits
of the library called directly from C++ (cohort_py_reference) over many random inputs."""

import math

import numpy as np
import pytest

import cohort

SWITCHINGS = ["sign", "saturation", "tanh"]


def bits(values):
    return [float(v).hex() for v in np.asarray(values, dtype=np.float64).ravel()]


# The hand-computed values of tests/unit/consensus_test.cpp and apf_test.cpp.

def test_formation_matches_equation_7_and_9_by_hand():
    # xi = ((p_i - h_i) - (p_j - h_j)) + ((p_i - h_i) - p_k) = (-3, 3, 0)
    p, h = [1, 2, 0], [0.5, 0, 0]
    neighbours = [[0, 0, 0], [3, 1, 0]]
    offsets = [[-1, 0, 0], [0, 0, 0]]  # a follower's slot, then the leader (a reference)
    xi = cohort.formation_error(p, h, neighbours, offsets)
    assert list(xi) == [-3.0, 3.0, 0.0]
    u = cohort.formation_control(p, h, neighbours, offsets, k_f=2.0, gamma=0.1, switching="sign")
    assert u[0] == pytest.approx(6.1, rel=1e-15) and u[1] == pytest.approx(-6.1, rel=1e-15)
    assert u[2] == 0.0  # sgn(0) = 0
    assert list(u) == list(cohort.consensus_control(xi, 2.0, 0.1, "sign"))


def test_containment_matches_equation_16_and_14_by_hand():
    zeta = cohort.containment_error([0, 0, 0], [[1, 0, 0], [0, 2, 0]])
    assert list(zeta) == [-1.0, -2.0, 0.0]
    u = cohort.containment_control([0, 0, 0], [[1, 0, 0], [0, 2, 0]], k_c=1.5, mu=0.2)
    assert u[0] == pytest.approx(1.7, rel=1e-15) and u[1] == pytest.approx(3.2, rel=1e-15)
    # Zero at the centroid of three leaders.
    centroid = cohort.containment_error([1, 1, 0], [[0, 0, 0], [3, 0, 0], [0, 3, 0]])
    assert list(centroid) == [0.0, 0.0, 0.0]
    assert list(cohort.containment_control([1, 1, 0], [[0, 0, 0], [3, 0, 0], [0, 3, 0]])) == [0, 0, 0]


def test_switching_terms():
    assert list(cohort.switching_term([-2, 0, 3], "sign")) == [-1.0, 0.0, 1.0]
    sat = cohort.switching_term([0.01, -0.2, 0], "saturation", 0.05)
    assert sat[0] == pytest.approx(0.2, rel=1e-15) and sat[1] == -1.0 and sat[2] == 0.0
    assert cohort.switching_term([0.05, 0, 0], "tanh", 0.05)[0] == math.tanh(1.0)


APF = {"k_rep": 0.3, "d_max": 1.5, "d_min": 0.02}


def test_apf_matches_equations_19_to_22():
    assert cohort.obstacle_effective_distance(1.5, 0.2, 0.1) == pytest.approx(2.0 - (0.2 + 0.5 + 0.1))
    assert cohort.agent_effective_distance(2.0, 0.2, 0.3, 0.1) == pytest.approx(2.0 - (0.2 + 0.3 + 0.2))
    assert cohort.apf_potential(0.5, **APF) == pytest.approx(0.5 * 0.3 * (1 / 0.5 - 1 / 1.5) ** 2,
                                                             rel=1e-15)
    assert cohort.apf_potential(1.5, **APF) == 0.0 and cohort.apf_potential(2.0, **APF) == 0.0
    force, clamped = cohort.apf_force(1.5000001, [0, 1, 0], **APF)
    assert list(force) == [0.0, 0.0, 0.0] and not clamped
    # The force is -dU/dd (numerically), not the report's squared bracket.
    h = 1e-6
    numeric = -(cohort.apf_potential(0.5 + h, **APF) - cohort.apf_potential(0.5 - h, **APF)) / (2 * h)
    assert np.linalg.norm(cohort.apf_force(0.5, [1, 0, 0], **APF)[0]) == pytest.approx(numeric, abs=1e-6)
    # Capped, not infinite, at and inside d_min.
    cap = cohort.apf_force(APF["d_min"], [0, 0, 1], **APF)[0][2]
    for d in (APF["d_min"], APF["d_min"] / 2, 0.0, -0.05, -10.0):
        force, clamped = cohort.apf_force(d, [0, 0, 1], **APF)
        assert clamped and force[2] == cap and math.isfinite(cohort.apf_potential(d, **APF))


# The same bits as C++.

def random_cases(rng, count):
    cases = []
    for k in range(count):
        m = int(rng.integers(0, 6))
        sw = SWITCHINGS[k % 3]
        base = {"p": rng.normal(size=3).tolist(), "positions": rng.normal(scale=3, size=(m, 3)).tolist(),
                "k": float(rng.uniform(0.1, 5)), "c": float(rng.uniform(0, 1)), "switching": sw,
                "eps": float(rng.uniform(0.01, 0.5))}
        if m and k % 5 == 0:
            base["positions"][0] = base["p"]  # a zero error component on purpose: sgn(0)
        cases.append(dict(base, fn="formation_control", h=rng.normal(size=3).tolist(),
                          offsets=rng.normal(size=(m, 3)).tolist()))
        cases.append(dict(base, fn="containment_control"))
    return cases


def test_controllers_equal_cpp_to_the_last_bit(reference):
    cases = random_cases(np.random.default_rng(8), 300)
    expected = reference(cases)
    for case, want in zip(cases, expected):
        positions = np.array(case["positions"]).reshape(-1, 3)
        if case["fn"] == "formation_control":
            offsets = np.array(case["offsets"]).reshape(-1, 3)
            error = cohort.formation_error(case["p"], case["h"], positions, offsets)
            u = cohort.formation_control(case["p"], case["h"], positions, offsets, k_f=case["k"],
                                         gamma=case["c"], switching=case["switching"],
                                         boundary_layer=case["eps"])
        else:
            error = cohort.containment_error(case["p"], positions)
            u = cohort.containment_control(case["p"], positions, k_c=case["k"], mu=case["c"],
                                           switching=case["switching"], boundary_layer=case["eps"])
        assert bits(error) == bits(want["error"]), case
        assert bits(u) == bits(want["u"]), case


def test_apf_equals_cpp_to_the_last_bit(reference):
    rng = np.random.default_rng(9)
    cases = []
    for _ in range(200):
        d = float(rng.uniform(-0.2, 2.0))
        grad = rng.normal(size=3)
        cases.append({"fn": "apf_force", "d": d, "grad": (grad / np.linalg.norm(grad)).tolist(), **APF})
    expected = reference(cases)
    for case, want in zip(cases, expected):
        force, clamped = cohort.apf_force(case["d"], case["grad"], **APF)
        assert bits(force) == bits(want["force"]) and clamped == want["clamped"]
        assert bits([cohort.apf_potential(case["d"], **APF)]) == bits([want["potential"]])


def test_apf_repulsion_is_the_sum_of_its_terms(reference):
    # The binding takes the total from the per-agent decision; the reference sums apf_force term
    # by term: the two agree to the last bit, and the clamped counts agree.
    rng = np.random.default_rng(10)
    cases = []
    for _ in range(100):
        k, m = int(rng.integers(0, 4)), int(rng.integers(0, 5))
        normals = rng.normal(size=(k, 3))
        normals /= np.linalg.norm(normals, axis=1, keepdims=True) if k else 1
        cases.append({"fn": "apf_repulsion", "p": rng.normal(size=3).tolist(),
                      "radius": float(rng.uniform(0.1, 0.4)),
                      "distances": rng.uniform(0.0, 2.0, size=k).tolist(), "normals": normals.tolist(),
                      "bodies": rng.normal(scale=1.0, size=(m, 3)).tolist(),
                      "radii": rng.uniform(0.1, 0.4, size=m).tolist(),
                      "k_rep": 0.05, "d_safe": 0.1, "d_max": 1.0, "d_min": 0.01})
    expected = reference(cases)
    nonzero = 0
    for case, want in zip(cases, expected):
        force, clamped = cohort.apf_repulsion(
            case["p"], case["radius"],
            obstacle_distances=case["distances"], obstacle_normals=np.reshape(case["normals"], (-1, 3)),
            agent_positions=np.reshape(case["bodies"], (-1, 3)), agent_radii=case["radii"],
            k_rep=0.05, d_safe=0.1, d_max=1.0, d_min=0.01)
        assert bits(force) == bits(want["force"]), case
        assert clamped == want["clamped"]
        nonzero += bool(np.any(force != 0))
    assert nonzero > 50  # most cases do push


def test_apf_repulsion_pushes_away():
    # One sphere of radius 0.5 at the origin, the agent 1 m away on +x: pushed along +x.
    p = np.array([1.0, 0.0, 0.0])
    force, clamped = cohort.apf_repulsion(p, 0.2, obstacle_distances=[0.5], obstacle_normals=[[1, 0, 0]])
    d = cohort.obstacle_effective_distance(0.5, 0.2, 0.1)
    assert list(force) == list(cohort.apf_force(d, [1, 0, 0])[0])
    assert force[0] > 0 and force[1] == 0 and clamped == 0
