"""The grid posterior of a one-speed problem (recon.analysis.inverse.grid_posterior), the cheap
check of the sampler and the CI guard of recon validate --inverse: against its closed form."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from recon.analysis.inverse import grid_posterior
from recon.analysis.reconstruct import Problem
from recon.errors import SceneError

SCENE = Path(__file__).parent / "data" / "sbc_collinear.toml"


def test_the_grid_posterior_of_a_linear_gaussian_speed_is_its_closed_form():
    """b's speed fixed at the scene's 5 m/s, a's the one unknown: the rigid impact makes a's delta-V
    ka (v_a - 5) and b's separation velocity 5 + kb (v_a - 5), both measured with std 0.4; under a
    flat prior the posterior of v_a is Gaussian with precision (ka^2 + kb^2) / 0.4^2 about the
    least-squares value; median, q05 and q95 are its mean and mean -+ 1.645 sd."""
    problem = Problem.from_file(SCENE)
    problem = replace(problem, unknowns=tuple(u for u in problem.unknowns if u.name == "vehicles.a.speed"))
    e, ma, mb, sigma = 0.2, 1500.0, 1200.0, 0.4
    ka, kb = (1 + e) * mb / (ma + mb), (1 + e) * ma / (ma + mb)
    precision = (ka**2 + kb**2) / sigma**2
    mean = 5.0 + 5.0 * (ka + kb) / (ka**2 + kb**2)  # least squares of ka x = 5 and kb x = 5, x = v_a - 5
    sd = 1.0 / math.sqrt(precision)
    g = grid_posterior(problem, coarse=21, fine=0.02, workers=1)
    assert g["failed"] == 0
    assert g["median"] == pytest.approx(mean, abs=0.03 * sd)
    assert g["q05"] == pytest.approx(mean - 1.6449 * sd, abs=0.05 * sd)
    assert g["q95"] == pytest.approx(mean + 1.6449 * sd, abs=0.05 * sd)


def test_the_grid_posterior_is_for_one_unknown():
    with pytest.raises(SceneError, match="one unknown, got 2"):
        grid_posterior(Problem.from_file(SCENE), workers=1)
