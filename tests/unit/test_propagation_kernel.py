"""The fused grid kernel (model.propagation.kernel) against the numpy chain it fuses.

The reference is PropagationChain.reduce with the tabulated sub-band method and the same per-chunk
A-weighted exposure / peak reduction as the scenario (sampling.chunk_sums): the kernel evaluates the same
equations in one pass, so the two must agree to float32 rounding of the numpy chain (< 1e-3 dB), for a
curved, banked, descending path with phi-dependent and phi-independent spectra, broadband and tone Doppler
treatment, and every absorption / ground option the kernel supports (Chien-Soroka, AIR 5662, none).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from model import bands
from model.atmosphere import Atmosphere
from model.propagation import kernel, sampling
from model.propagation.geometry import SourcePath
from model.propagation.propagate import PropagationChain, PropagationOptions
from model.sources.base import PHI_GRID, THETA_GRID, SourceSpectrum


def curved_descent(n=61):
    """A descending, turning, banked path (no symmetry) with speed changes."""
    t = np.linspace(0.0, 120.0, n)
    chi = np.pi + np.radians(20.0) * np.sin(t / 40.0)
    v = 75.0 + 0.1 * t
    gamma = np.full(n, np.radians(-3.0))
    x = 9000.0 + np.cumsum(np.append(0.0, v[:-1] * np.cos(chi[:-1]) * np.diff(t)))
    y = np.cumsum(np.append(0.0, v[:-1] * np.sin(chi[:-1]) * np.diff(t)))
    z = 600.0 - np.cumsum(np.append(0.0, v[:-1] * np.sin(3.0 * np.pi / 180) * np.diff(t)))
    return SourcePath.from_flight_path(t, x, y, z, v, gamma, chi, alpha=np.radians(4.0),
                                       bank=np.radians(10.0) * np.cos(t / 30.0))


def spectra(n, rng):
    base = 10.0 ** rng.uniform(-3.0, 1.0, (n, 24, THETA_GRID.size))
    phi = base[..., None] * np.linspace(1.0, 0.3, PHI_GRID.size)
    return (SourceSpectrum("broadband", base), SourceSpectrum("broadband", phi, phi=PHI_GRID),
            SourceSpectrum("fan_tone", base))


def grid(nx=15, ny=9):
    x, y = np.meshgrid(np.linspace(-2000.0, 12000.0, nx), np.linspace(-4000.0, 4000.0, ny))
    pos = np.stack([x.ravel(), y.ravel(), np.full(x.size, 1.2)], axis=1)
    return pos, np.full(x.size, 1.2)


def reference(chain, src, pos, h, tonal=False):
    parts = chain.reduce(src, pos, sampling.chunk_sums, observer_height=h, installation=False,
                         tonal=tonal)
    return np.concatenate([e for e, _ in parts]), np.concatenate([m for _, m in parts])


BASE = dict(method="tabulated", installation_term=False)


@pytest.mark.parametrize("opts", [
    {},
    {"ground": None},
    {"ground": "air5662"},
    {"absorption": None},
    {"absorption": "arp866a"},
    {"absorption": "arp5534", "doppler": False},
    {"convective_amplification": False, "impedance": False, "r_ref": 0.3048},
    {"threads": 1, "chunk_size": 7},
    {"absorption": "air1845"},
])
def test_kernel_equals_numpy_chain(opts):
    rng = np.random.default_rng(11)
    path = curved_descent()
    pos, h = grid()
    execution = {k: opts[k] for k in ("threads", "chunk_size") if k in opts}  # the chain's, not options
    physics = {k: v for k, v in opts.items() if k not in execution}
    chain = PropagationChain(path, Atmosphere(relative_humidity=0.6),
                             PropagationOptions(**{**BASE, **physics}), elevation=20.0, **execution)
    for src in spectra(path.n, rng):
        assert kernel.unsupported_reason(chain, src, pos, h) is None
        tonal = src.name == "fan_tone"  # the third spectrum of spectra() is propagated as tones
        e0, p0 = reference(chain, src, pos, h, tonal)
        e1, p1 = kernel.grid_exposure_kernel(chain, src, pos, h, np.ones(len(pos), int), tonal=tonal)
        np.testing.assert_allclose(bands.to_db(e1), bands.to_db(e0), atol=1e-3)
        np.testing.assert_allclose(bands.to_db(p1), bands.to_db(p0), atol=1e-3)


def test_kernel_subsampling_equals_numpy_chain_on_the_subsampled_path():
    # observer i integrating every k-th emission sample (the last kept) = the chain on that sub-path
    rng = np.random.default_rng(5)
    path = curved_descent()
    pos, h = grid(6, 4)
    src = spectra(path.n, rng)[1]
    chain = PropagationChain(path, options=PropagationOptions(**BASE))
    steps = np.array([1, 2, 4, 8] * 6)
    e1, p1 = kernel.grid_exposure_kernel(chain, src, pos, h, steps)
    for k in (2, 8):
        idx = np.unique(np.append(np.arange(0, path.n, k), path.n - 1))
        sub = SourcePath(path.t[idx], path.position[idx], path.velocity[idx], path.pitch[idx],
                         path.heading[idx], path.bank[idx])
        sel = steps == k
        # the sub-path's absorption table spans the same distances at each kept emission time
        e0, p0 = reference(PropagationChain(sub, options=chain.options),
                           replace(src, msp=src.msp[idx], valid=src.valid[idx]), pos, h)
        np.testing.assert_allclose(bands.to_db(e1[sel]), bands.to_db(e0[sel]), atol=0.02)
        np.testing.assert_allclose(bands.to_db(p1[sel]), bands.to_db(p0[sel]), atol=0.02)


def test_unsupported_cases_are_named():
    path = curved_descent()
    pos, h = grid(3, 3)
    src = SourceSpectrum("broadband", np.ones((path.n, 24, THETA_GRID.size)))
    for opts, word in (({"fast_ground_table": True}, "fast"),
                       ({"installation_term": True}, "installation"), ({"method": "exact"}, "exact")):
        chain = PropagationChain(path, options=PropagationOptions(**{**BASE, **opts}))
        assert word in kernel.unsupported_reason(chain, src, pos, h)
    chain = PropagationChain(path, options=PropagationOptions(**BASE))
    hills = pos.copy()
    hills[0, 2] = 30.0
    assert "altitudes" in kernel.unsupported_reason(chain, src, hills, h)


def test_no_part_to_propagate_is_a_clear_error():
    """Called without a broadband, tonal or flight-frame part the kernel says so (it raised an
    AttributeError on the missing part before)."""
    obs = np.array([[1000.0, 0.0, 1.2]])
    with pytest.raises(ValueError, match="nothing to propagate"):
        kernel.grid_exposure_kernel(None, None, obs, np.array([1.2]))
    with pytest.raises(ValueError, match="nothing to propagate"):
        kernel.grid_exposure_kernel(None, None, obs, np.array([1.2]), tone_phi_factor=np.ones(PHI_GRID.size))
