"""The paper's worked examples as data (Motoyama & Cai; docs/theory.md §11).  0-based indices."""

from __future__ import annotations

import numpy as np

W5 = np.exp(2j * np.pi * np.arange(1, 6) / 5)  # w^k for agent k = 1..5

SQUARE_F = np.array([1, 1j, -1, -1j])
SQUARE_V = np.column_stack([SQUARE_F, [1, 1, 0, 0], [0, 1, 1, 0], [0, 0, 1, 0]])
SQUARE_EIG = np.array([0, -1, -2, -3])
#: Example 1(i)'s closed loop, printed in Section IV.A (equal to F₁ there)
SQUARE_CLOSED_LOOP = np.array(
    [[-1, 0, 0, 1j], [1, -2, 0, -2 - 1j], [-1, 1, -3, 1 - 2j], [0, 0, 0, 0]]
)
COUPLED_A = np.array([[0, 0.5, 0, 0], [0, 0, 0, 0], [-0.5, 0, 0, 0], [0, 0, 2, 0]])
COUPLED_F = np.array([[-1, -0.5, 0, 1j], [1, -2, 0, -2 - 1j], [-0.5, 1, -3, 1 - 2j], [0, 0, -2, 0]])

CONSENSUS_V = np.array([[1, 1, 1, 1], [1, 1, 0, 1], [1, 0, 0, 1], [0, 0, 1, -1]], float).T
CONSENSUS_EIG = np.array([0, -1, -3, -4])
#: F₂' of Example 1(ii): λ₂ = −2 and v₄ = (0, 0, 1/2, −1)
CONSENSUS_FAST_V = np.array([[1, 1, 1, 1], [1, 1, 0, 1], [1, 0, 0, 1], [0, 0, 0.5, -1]]).T
CONSENSUS_FAST_EIG = np.array([0, -2, -3, -4])
CONSENSUS_FAST_F = np.array([[-4, 1, 2, 1], [-1, -2, 2, 1], [-2, 0, 0, 2], [0, 1, 2, -3]])

#: Example 2 (5-agent consensus, before the repair of entry (2,4))
EXAMPLE2_V = np.array(
    [[1, 0, 0, 0, 0], [1, 1, 0, 0, 1], [1, 0, 1, 1, -1], [1, 0, 0, 1, 0], [1, 0, 1, 0, 1]], float
)
EXAMPLE2_EIG = np.array([0, -1, -2, -3, -4])
EXAMPLE2_F = np.array(
    [
        [0, 0, 0, 0, 0],
        [2.5, -1, 1.5, -1.5, -1.5],
        [2, 0, -3, 0, 1],
        [3, 0, 0, -3, 0],
        [3, 0, 1, -1, -3],
    ]
)

SEC7_A = np.diag([1.6, 4.7, 3.0, -0.7, -4.2])
SEC7_B = np.diag([0.2, 1.5, -0.5, -3.3, -3.7])
PENTAGON_V = np.array(
    [[0, -1, 0, 0, 0], [0, 1, 0, 0, 0], [0, -2, -1, 1, 0], [0, -2, 0, -1, 0], [0, -2, 0, -2, 1]],
    complex,
)
PENTAGON_V[:, 0] = W5
PENTAGON_EIG = np.array([0, -1, -2, -3, -4])
PENTAGON_F = np.array(
    [
        [-10.5 - 1.8164j, 2.5 - 1.8164j, 0, 0, 0],
        [0.3333 + 0.2422j, -3.4667 + 0.2422j, 0, 0, 0],
        [-0.4721 - 2.3511j, -0.4721 - 2.3511j, 10, -2, 0],
        [-0.0442 - 0.4403j, 1.1679 - 0.4403j, 0, 0.697, 0],
        [-0.3979 + 0.4391j, 0.1427 + 0.4391j, 0, -0.5405, -0.0541],
    ]
)

RIGID_V = np.column_stack([np.ones(5), W5, np.eye(5)[:, 2:]]).astype(complex)
RIGID_EIG = np.array([0, 0, -1, -2, -3])
RIGID_F = np.array(
    [
        [-8, 0, 0, 0, 0],
        [0, -3.1333, 0, 0, 0],
        [0.618 + 1.9021j, -2.618 - 1.9021j, 8, 0, 0],
        [-0.303 + 0.9326j, -0.303 - 0.9326j, 0, 0.3939, 0],
        [-1.0614 + 0.7711j, 0.2506 - 0.7711j, 0, 0, -0.3243],
    ]
)

ENCIRCLE_A = np.diag([1.6, 4.7, 3.0, -0.7, -4.2, 0])
ENCIRCLE_B = np.diag([0.2, 1.5, -0.5, -3.3, -3.7, 1])
ENCIRCLE_V = np.column_stack([np.ones(6), np.append(W5, 0), np.eye(6)[:, 1:5]]).astype(complex)
ENCIRCLE_EIG = np.array([0, 1j, -1, -2, -3, -4])
ENCIRCLE_F = np.array(
    [
        [-8 + 5j, 0, 0, 0, 0, -5j],
        [-0.428 + 0.84j, -3.8, 0, 0, 0, 1.0947 - 0.84j],
        [4.4116 - 0.7331j, 0, 10, 0, 0, -8.4116 + 0.7331j],
        [0.5574 + 0.7795j, 0, 0, 0.697, 0, -1.4664 - 0.7795j],
        [-0.5911 + 0.9447j, 0, 0, 0, -0.0541, -0.49 - 0.9447j],
        [0, 0, 0, 0, 0, 0],
    ]
)
