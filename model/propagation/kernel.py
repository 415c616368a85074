"""Fused single-pass kernel for grid exposure and peak level: the production grid path.

For every (emission sample, observer) pair the kernel evaluates exactly the chain of
:mod:`model.propagation.propagate` with the ``"tabulated"`` sub-band method (docs/PROPAGATION.md §6):
geometry (:func:`.geometry.compute_geometry`: distance, body-frame emission angles theta and |phi|,
ray elevation, Mach number toward the observer, Jacobian dt_r/dt_e), bilinear directivity
interpolation in (theta, |phi|) of the source mean-square pressure (:func:`.geometry.interpolate_spectrum`),
spherical spreading, impedance ratio and convective amplification (:mod:`.spreading`), Doppler re-banding
(energy-conserving fractional band shift for broadband, line shift for tones, :mod:`.doppler`), the
band absorption factor tabulated in lg r per emission time and the Chien-Soroka band ground factor
tabulated in (sqrt(sin beta), lg r) (:class:`.ground.GroundTable`), the A-weighting (IEC 61672-1,
:data:`model.bands.A_WEIGHTING`), and the trapezoidal exposure integral on emission time with the
Jacobian (:func:`.geometry.exposure`). It accumulates the A-weighted exposure [Pa^2 s] and the peak
A-weighted mean-square pressure [Pa^2] per observer in one pass, with no (n_t, n_obs, 24) temporaries:
the numpy chain needs about 30 passes over such arrays.

The numpy chain (:meth:`.propagate.PropagationChain.reduce`) stays the readable reference; the kernel is
tested against it (tests/unit/test_propagation_kernel.py). Compiled with numba (``nogil``, so observer
chunks run in parallel Python threads; numba's own parallel threading layers are avoided because the
dashboard calls the model from several threads). Arithmetic is float64 (the numpy chain carries the
spectra in float32), the tables are the chain's own float32 tables.

Scope (:func:`unsupported_reason` says why a case falls back to the numpy chain): the tabulated method
(``method="tabulated"``, or ``"auto"`` above ``exact_limit`` pairs for the whole observer set, as
:meth:`.propagate.PropagationChain.reduce` and ``model.scenario`` decide it), observers at one
altitude and one height above ground (flat terrain, a regular grid), every ground mode (Chien-Soroka,
AIR 5662, none) with the bilinear ground table, the installation term applied at the source
(``installation_term`` off or ``"propeller"``), any absorption method.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .. import bands
from ..atmosphere import speed_of_sound
from ..sources.base import SourceSpectrum
from . import spreading as sp
from .geometry import MAX_MACH, compute_geometry, prepare_spectrum, trapezoid_weights

LG_E = 1.0 / np.log(10.0)  # lg e
LG_E10 = 10.0 * LG_E
#: Observers per kernel call (bounds the per-call working set; chunks run in parallel threads).
CHUNK = 256


class Emission(NamedTuple):
    """Per emission time (n_t rows) inputs of :func:`_exposure_chunk`."""

    pos: NDArray  # (n_t, 3) source position [m]
    vel: NDArray  # (n_t, 3) source velocity [m/s]
    rot: NDArray  # (n_t, 3, 3) runway frame -> body frame rotation
    c_src: NDArray  # speed of sound at the source [m/s]
    c_bar: NDArray  # path-mean speed of sound to the observers' altitude [m/s]
    imp: NDArray  # impedance ratio [-]
    ux: NDArray  # ground-track direction, x component
    uy: NDArray  # ground-track direction, y component


class Spectra(NamedTuple):
    """Source matrices (rows of 24 bands, :func:`.geometry.prepare_spectrum`) and their grids."""

    src: NDArray  # broadband part, chain-amplified, on (theta[, phi])
    tsrc: NDArray  # tonal part (line shift), theta[, phi] rows
    t_lo: NDArray  # per emission time, first band with a non-zero tone
    t_hi: NDArray  # per emission time, one past the last band with a non-zero tone
    fsrc: NDArray  # flight-frame broadband part (no chain amplification)
    t_fac: NDArray  # phi factor on phi-less tonal / flight-frame parts
    theta_grid: NDArray  # [rad], uniform
    phi_grid: NDArray  # [rad], uniform


class Tables(NamedTuple):
    """Band tables: absorption in lg r per emission time, ground in (sqrt sin beta, lg r), A-weighting."""

    ab_tab: NDArray
    ab_dtab: NDArray
    ab_l0: NDArray
    ab_scale: NDArray
    ab_nr: int
    g_rows: NDArray
    g_drows: NDArray
    g_lr0: float
    g_dlr: float
    g_nu: int
    g_nr: int
    aw: NDArray


class Switches(NamedTuple):
    """Scalar options of :func:`_exposure_chunk`."""

    r_ref: float
    conv_exp: float
    spreading: bool
    doppler: bool
    has_tone: bool
    tone_sep: bool
    has_flight: bool
    flight_sep: bool
    has_phi: bool
    has_abs: bool
    has_ground: bool
    air5662: bool


@njit(cache=True, nogil=True, inline="always")
def _ubracket(g0, inv_d, n, x):
    """Index i and weight w of x on the uniform grid ``g0 + i / inv_d`` (i < n), clamped (as
    geometry._bracket on that grid)."""
    u = (x - g0) * inv_d
    if u <= 0.0:
        return 0, 0.0
    if u >= n - 1.0:
        return n - 2, 1.0
    i = int(u)
    if i > n - 2:
        i = n - 2
    return i, u - i


@njit(cache=True, nogil=True, fastmath=True)
def _exposure_chunk(obs, samples, wts, em, spec, tab, sw, energy, peak):
    """Accumulate exposure and peak of the observers ``obs`` (m, 3) over the emission samples
    ``samples`` (trapezoidal weights ``wts`` [s]) into ``energy`` and ``peak`` (m,).

    ``em`` (:class:`Emission`): per emission time inputs; ``spec`` (:class:`Spectra`): ``src`` the
    broadband part of the source (re-banded), ``tsrc`` (with ``sw.has_tone``) its tonal part on the same
    grids (line-shifted, :func:`.doppler.shift_tones`), non-zero only in the bands
    ``t_lo[t] <= b < t_hi[t]`` of emission time t (tones occupy a few bands: only those are evaluated).
    ``tone_sep``: ``tsrc`` has no phi axis and is multiplied by the phi factor ``t_fac`` on ``phi_grid``
    (the engine-installation term; linear in |phi|, which equals the bilinear interpolation of the
    product matrix). ``fsrc`` (with ``has_flight``): broadband components whose source model includes
    their convective amplification (``Component.convective_amplification`` ``"source"``): re-banded
    like ``src`` but without the factor ``(1 - M cos theta_v)^-conv_exp``; with ``flight_sep`` it has no
    phi axis and is multiplied by ``t_fac`` like the tones. ``tab`` (:class:`Tables`), ``sw``
    (:class:`Switches`).

    The A-weighted level is a linear function of the source spectrum, sum_j W_j rec_j with the received
    band weights W_j (A-weighting x absorption x ground at the received band j) and the re-banded
    spectrum rec_j = (1 - q) s_{j-n} + q s_{j-n-1} (energy-conserving fractional shift by n + q bands,
    :func:`.doppler.reband_broadband`); it is evaluated as sum_i W'_i s_i with the transposed weights
    W'_i = (1 - q) W_{i+n} + q W_{i+n+1}, the tones as sum_i W_{i+k} t_i (line shift by k = round(n + q)
    bands), so no re-banded spectrum is built. Angles on the uniform (theta, |phi|) grids are bracketed
    directly.

    ``air5662``: the ground factor at normal incidence (the AIR 5662 reference microphone under the
    path) times the over-ground attenuation 10^(-Gamma(l) A(beta) / 10) (:mod:`.lateral`), with the
    lateral distance l from the ground-track direction (``ux``, ``uy``) per emission time."""
    m = obs.shape[0]
    aw = tab.aw
    nb = aw.size
    src, tsrc, fsrc, t_fac = spec.src, spec.tsrc, spec.fsrc, spec.t_fac
    theta_grid, phi_grid = spec.theta_grid, spec.phi_grid
    has_phi, has_tone, has_flight = sw.has_phi, sw.has_tone, sw.has_flight
    tone_sep, flight_sep = sw.tone_sep, sw.flight_sep
    conv_exp = sw.conv_exp
    r_ref = sw.r_ref
    ab_nr, g_nu, g_nr = tab.ab_nr, tab.g_nu, tab.g_nr
    g_lr0, g_dlr = tab.g_lr0, tab.g_dlr
    pos, vel, rot = em.pos, em.vel, em.rot
    n_th = theta_grid.size
    n_ph = phi_grid.size if has_phi else 1
    th0 = theta_grid[0]
    th_inv = (n_th - 1) / (theta_grid[n_th - 1] - theta_grid[0])
    ph0 = phi_grid[0]
    ph_inv = (phi_grid.size - 1) / (phi_grid[phi_grid.size - 1] - phi_grid[0])
    wr_ = np.empty(nb)  # received band weights W_j
    ws_ = np.empty(nb)  # emitted band weights W'_i
    lo, hi = 0, 0
    for o in range(m):
        energy[o] = 0.0
        peak[o] = 0.0
    for si in range(samples.size):
        t = samples[si]
        w_t = wts[si]
        px, py, pz = pos[t, 0], pos[t, 1], pos[t, 2]
        vx, vy, vz = vel[t, 0], vel[t, 1], vel[t, 2]
        if has_tone:
            lo, hi = spec.t_lo[t], spec.t_hi[t]
        for o in range(m):
            dx = obs[o, 0] - px
            dy = obs[o, 1] - py
            dz = obs[o, 2] - pz
            r = np.sqrt(dx * dx + dy * dy + dz * dz)
            if r < 1.0:  # geometry.compute_geometry min_distance
                r = 1.0
            inv_r = 1.0 / r
            ln_r = np.log(r)
            nx, ny, nz = dx * inv_r, dy * inv_r, dz * inv_r
            b0 = rot[t, 0, 0] * nx + rot[t, 0, 1] * ny + rot[t, 0, 2] * nz
            b0 = min(1.0, max(-1.0, b0))
            theta = np.arccos(b0)
            vdn = vx * nx + vy * ny + vz * nz
            mach = vdn / em.c_src[t]
            jac = 1.0 - vdn / em.c_bar[t]
            ln_d = np.log(1.0 - mach)  # -ln D, D the Doppler factor
            scal = em.imp[t]
            if sw.spreading:
                scal *= (r_ref * inv_r) * (r_ref * inv_r)
            inv_amp = 1.0  # 1 / the convective amplification, for the flight-frame part
            if conv_exp != 0.0:
                inv_amp = np.exp(conv_exp * ln_d)
                scal /= inv_amp
            # received band weights: A-weighting x absorption (lg r table per emission time) x ground
            # ((sqrt sin beta, lg r) table)
            for b in range(nb):
                wr_[b] = aw[b]
            if sw.has_abs:
                pa = (ln_r - tab.ab_l0[t]) * tab.ab_scale[t]
                pa = min(max(pa, 0.0), ab_nr - 1.0)
                ja = min(int(pa), ab_nr - 2)
                wa = pa - ja
                ka = t * ab_nr + ja
                for b in range(nb):
                    wr_[b] *= tab.ab_tab[ka, b] + tab.ab_dtab[ka, b] * wa
            sb = min(1.0, max(0.0, -nz))  # sin(beta), beta the ray elevation at the observer (>= 0)
            if sw.air5662:
                # lateral.over_ground_db (A(beta), 0 above 50 deg) x lateral.distance_factor (Gamma(l))
                beta_deg = np.degrees(np.arcsin(sb))
                a_db = 1.137 - 0.0229 * beta_deg + 9.72 * np.exp(-0.142 * beta_deg) \
                    if beta_deg <= 50.0 else 0.0
                lat = abs(dx * em.uy[t] - dy * em.ux[t])
                gam = 1.089 * (1.0 - np.exp(-0.00274 * lat)) if lat <= 914.0 else 1.0
                scal *= 10.0 ** (-0.1 * gam * a_db)
                sb = 1.0  # ground reflection of the reference microphone under the path
            if sw.has_ground:
                u = np.sqrt(sb) * (g_nu - 1)
                iu = min(int(u), g_nu - 2)
                wu = u - iu
                lr = ln_r * LG_E
                lr = min(max(lr, g_lr0), g_lr0 + g_dlr * (g_nr - 1))
                vr = (lr - g_lr0) / g_dlr
                jr = min(int(vr), g_nr - 2)
                wr = vr - jr
                kg = iu * g_nr + jr
                kh = kg + g_nr
                for b in range(nb):
                    a = tab.g_rows[kg, b] + tab.g_drows[kg, b] * wr
                    c = tab.g_rows[kh, b] + tab.g_drows[kh, b] * wr
                    wr_[b] *= a + (c - a) * wu
            # emitted band weights: the transpose of the Doppler re-banding (doppler.reband_broadband)
            k_tone = 0
            if sw.doppler:
                shift = -LG_E10 * ln_d  # 10 lg D
                n_int = int(np.floor(shift))
                q = shift - n_int
                k_tone = int(np.rint(shift))  # lines: the whole tone energy to the band + round(shift)
                for i in range(nb):
                    ws_[i] = 0.0
                for i in range(max(0, -n_int), min(nb, nb - n_int)):
                    ws_[i] += (1.0 - q) * wr_[i + n_int]
                for i in range(max(0, -n_int - 1), min(nb, nb - n_int - 1)):
                    ws_[i] += q * wr_[i + n_int + 1]
            else:
                for i in range(nb):
                    ws_[i] = wr_[i]
            j0 = max(lo, -k_tone)
            j1 = min(hi, nb - k_tone)
            # directivity: linear in theta (bilinear in (theta, |phi|)), summed with the weights
            it, wt = _ubracket(th0, th_inv, n_th, theta)
            vt = 1.0 - wt
            la = 0.0
            if has_phi:
                b1 = rot[t, 1, 0] * nx + rot[t, 1, 1] * ny + rot[t, 1, 2] * nz
                b2 = rot[t, 2, 0] * nx + rot[t, 2, 1] * ny + rot[t, 2, 2] * nz
                ip, wp = _ubracket(ph0, ph_inv, n_ph, abs(np.arctan2(b1, b2)))
                k00 = (t * n_th + it) * n_ph + ip
                k10 = k00 + n_ph
                w00 = vt * (1.0 - wp)
                w01 = vt * wp
                w10 = wt * (1.0 - wp)
                w11 = wt * wp
                acc = 0.0
                for b in range(nb):
                    acc += ws_[b] * (src[k00, b] * w00 + src[k00 + 1, b] * w01 + src[k10, b] * w10
                                     + src[k10 + 1, b] * w11)
                la += acc
                kt = t * n_th + it
                fp = t_fac[ip] + (t_fac[ip + 1] - t_fac[ip]) * wp
                if has_flight and flight_sep:
                    acc = 0.0
                    for b in range(nb):
                        acc += ws_[b] * (fsrc[kt, b] * vt + fsrc[kt + 1, b] * wt)
                    la += acc * fp * inv_amp
                elif has_flight:
                    acc = 0.0
                    for b in range(nb):
                        acc += ws_[b] * (fsrc[k00, b] * w00 + fsrc[k00 + 1, b] * w01 + fsrc[k10, b] * w10
                                         + fsrc[k10 + 1, b] * w11)
                    la += acc * inv_amp
                if has_tone and tone_sep:
                    acc = 0.0
                    for b in range(j0, j1):
                        acc += wr_[b + k_tone] * (tsrc[kt, b] * vt + tsrc[kt + 1, b] * wt)
                    la += acc * fp
                elif has_tone:
                    acc = 0.0
                    for b in range(j0, j1):
                        acc += wr_[b + k_tone] * (tsrc[k00, b] * w00 + tsrc[k00 + 1, b] * w01
                                                  + tsrc[k10, b] * w10 + tsrc[k10 + 1, b] * w11)
                    la += acc
            else:
                k0 = t * n_th + it
                acc = 0.0
                for b in range(nb):
                    acc += ws_[b] * (src[k0, b] * vt + src[k0 + 1, b] * wt)
                la += acc
                if has_flight:
                    acc = 0.0
                    for b in range(nb):
                        acc += ws_[b] * (fsrc[k0, b] * vt + fsrc[k0 + 1, b] * wt)
                    la += acc * inv_amp
                if has_tone:
                    acc = 0.0
                    for b in range(j0, j1):
                        acc += wr_[b + k_tone] * (tsrc[k0, b] * vt + tsrc[k0 + 1, b] * wt)
                    la += acc
            la *= scal
            energy[o] += w_t * jac * la
            if la > peak[o]:
                peak[o] = la


def unsupported_reason(chain, source: SourceSpectrum, positions, heights) -> str | None:
    """Why the kernel cannot evaluate this case exactly like the numpy chain (None when it can).

    Parameters
    ----------
    chain : PropagationChain
        The chain (path, atmosphere, options, elevation).
    source : SourceSpectrum
        The spectrum whose theta and phi grids the kernel would bracket (they must be uniform).
    positions : array_like
        Observer positions in the runway frame [m], shape (n_obs, 3).
    heights : array_like
        Observer heights above the ground [m], shape (n_obs,).

    Returns
    -------
    str or None
        The reason, or None when the kernel applies.
    """
    o = chain.options
    n_pairs = chain.path.n * len(positions)
    if o.method == "exact" or (o.method == "auto" and n_pairs <= o.exact_limit):
        return "the exact sub-band method was asked for (or chosen by 'auto' for a small set)"
    if o.ground is not None and o.fast_ground_table:
        return "fast_ground_table"
    if o.installation_term and o.installation != "propeller":
        return "installation term in the chain (the scenario applies it at the source)"
    z = np.asarray(positions, float)[:, 2]
    h = np.asarray(heights, float)
    if z.size and (np.ptp(z) > 0.0 or np.ptp(h) > 0.0):
        return "observers at several altitudes or heights"
    for grid in (source.theta, source.phi):
        if grid is not None and not _uniform(grid):
            return "directivity grid not uniformly spaced"
    path = chain.path
    c_src = speed_of_sound(chain.atmosphere.temperature(chain.elevation + path.position[:, 2]))
    if np.max(np.linalg.norm(path.velocity, axis=1) / c_src) >= MAX_MACH:
        return "source Mach number near the numpy chain's limit (its check raises there)"
    return None


def _uniform(grid) -> bool:
    """Whether the increasing angle ``grid`` [rad] is uniformly spaced (the kernel brackets directly)."""
    d = np.diff(np.asarray(grid, float))
    return d.size > 0 and bool(np.all(d > 0)) and bool(np.allclose(d, d[0], rtol=1e-9, atol=0.0))


def _sum(a: SourceSpectrum, b: SourceSpectrum) -> SourceSpectrum:
    return a + b


def common_grids(source: SourceSpectrum | None, tones: SourceSpectrum | None, tone_phi_factor=None,
                 expand_tones: bool = True):
    """The broadband and tonal parts on one (theta, phi) grid.

    A phi-independent broadband part is repeated over the tones' phi grid; a phi-independent tonal part is
    expanded over the broadband part's phi grid times ``tone_phi_factor`` when ``expand_tones`` (else left
    for the kernel, which applies the factor itself); a missing broadband part is zero.

    Parameters
    ----------
    source : SourceSpectrum or None
        Broadband part [Pa^2 at r_ref].
    tones : SourceSpectrum or None
        Tonal part [Pa^2 at r_ref], on the same emission samples and theta grid.
    tone_phi_factor : array_like, optional
        Factor [-] on a phi-less tonal part over the broadband part's phi grid (ones by default).
    expand_tones : bool, optional
        Expand a phi-less tonal part over the phi grid here.

    Returns
    -------
    source : SourceSpectrum
    tones : SourceSpectrum or None

    Raises
    ------
    ValueError
        The two parts on different theta grids, or on different phi grids.
    """
    if source is None:
        source = SourceSpectrum(tones.name, np.zeros_like(tones.msp), tones.theta, tones.phi, tones.valid)
    if tones is None:
        return source, None
    if not np.allclose(source.theta, tones.theta):
        raise ValueError("the broadband and tonal parts must share the theta grid")
    if source.phi is None and tones.phi is not None:
        source = SourceSpectrum(source.name, np.repeat(source.msp[..., None], tones.phi.size, axis=3),
                                source.theta, tones.phi, source.valid)
    elif source.phi is not None and tones.phi is None:
        if expand_tones:
            fac = np.ones(source.phi.size) if tone_phi_factor is None else np.asarray(tone_phi_factor)
            tones = SourceSpectrum(tones.name, tones.msp[..., None] * fac, tones.theta, source.phi,
                                   tones.valid)
    elif source.phi is not None and not np.allclose(source.phi, tones.phi):
        raise ValueError("the broadband and tonal parts must share the phi grid")
    return source, tones


def flight_grids(source: SourceSpectrum | None, flight: SourceSpectrum | None):
    """The chain-amplified broadband part and the flight-frame part on grids the kernel takes.

    The flight-frame part holds the components whose source model includes their convective
    amplification. A missing ``source`` is zero on ``flight``'s grids, a phi-independent ``source`` is
    repeated over a phi-dependent ``flight``'s phi grid; a phi-independent ``flight`` beside a
    phi-dependent ``source`` is left so (the kernel multiplies it by the phi factor, as phi-less tones).

    Parameters
    ----------
    source : SourceSpectrum or None
        Chain-amplified broadband part [Pa^2 at r_ref].
    flight : SourceSpectrum or None
        Flight-frame broadband part [Pa^2 at r_ref], on the same emission samples and theta grid.

    Returns
    -------
    source : SourceSpectrum or None
    flight : SourceSpectrum or None

    Raises
    ------
    ValueError
        The two parts on different theta grids, or on different phi grids.
    """
    if flight is None:
        return source, None
    if source is None:
        return SourceSpectrum(flight.name, np.zeros_like(flight.msp), flight.theta, flight.phi,
                              flight.valid), flight
    if not np.allclose(source.theta, flight.theta):
        raise ValueError("the broadband and flight-frame parts must share the theta grid")
    if source.phi is None and flight.phi is not None:
        source = SourceSpectrum(source.name, np.repeat(source.msp[..., None], flight.phi.size, axis=3),
                                source.theta, flight.phi, source.valid)
    elif source.phi is not None and flight.phi is not None and not np.allclose(source.phi, flight.phi):
        raise ValueError("the broadband and flight-frame parts must share the phi grid")
    return source, flight


def _samples(n: int, k: int, te: NDArray) -> tuple[NDArray, NDArray]:
    """Every k-th emission sample (the last always kept) and its trapezoidal weights [s]."""
    idx = np.unique(np.append(np.arange(0, n, k), n - 1))
    return idx.astype(np.int64), trapezoid_weights(te[idx])


def grid_exposure_kernel(chain, source: SourceSpectrum | None, positions, heights,
                         step: NDArray | None = None, tonal: bool = False,
                         tones: SourceSpectrum | None = None, tone_phi_factor: NDArray | None = None,
                         flight: SourceSpectrum | None = None, blocks: list | None = None
                         ) -> tuple[NDArray, NDArray]:
    """A-weighted exposure and peak A-weighted mean-square pressure at many observers, in one fused pass.

    Observer i integrates every ``step[i]``-th emission sample (the last kept), or, with ``blocks``, the
    observers of a block integrate that block's samples (trapezoidal weights on their emission times). The
    case must pass :func:`unsupported_reason`.

    Parameters
    ----------
    chain : PropagationChain
        The chain (path, atmosphere, options, elevation, ground tables).
    source : SourceSpectrum or None
        Broadband part [Pa^2 at r_ref] on the path's emission samples, on uniform theta (and phi) grids.
    positions : array_like
        Observer positions in the runway frame [m], shape (n_obs, 3), at one altitude.
    heights : array_like
        Observer heights above the ground [m], shape (n_obs,), all equal.
    step : array_like of int, optional
        Emission-sample stride per observer [-], >= 1, shape (n_obs,) (used without ``blocks``).
    tonal : bool, optional
        Propagate ``source`` itself as tones (added to ``tones``).
    tones : SourceSpectrum, optional
        Tonal part of the source (line Doppler shift).
    tone_phi_factor : numpy.ndarray, optional
        Factor [-] on the phi grid of ``source`` applied to a phi-less ``tones`` and a phi-less ``flight``
        part (the engine-installation term, without building the theta x phi matrix).
    flight : SourceSpectrum, optional
        Broadband components whose source model includes their convective amplification
        (``model.sources.registry.Component.convective_amplification`` ``"source"``), propagated without
        the chain's ``(1 - M cos theta_v)^-n``.
    blocks : list of (array_like, array_like), optional
        ``(observer indices, increasing emission-sample indices)`` covering every observer once
        (:func:`model.propagation.sampling.emission_blocks`).

    Returns
    -------
    energy : numpy.ndarray
        A-weighted sound exposure [Pa^2 s], shape (n_obs,).
    peak : numpy.ndarray
        Peak A-weighted mean-square pressure over the samples [Pa^2], shape (n_obs,).

    Raises
    ------
    ValueError
        No part at all, parts on different grids, a flight-frame part with a phi axis the broadband part
        lacks, or blocks not covering every observer once.

    References
    ----------
    [Thoma2022] §3.2; [IEC61672-1] (A-weighting); [ISO1996-1] (sound exposure).
    """
    if source is None and tones is None and flight is None:
        raise ValueError("nothing to propagate: give a broadband, tonal or flight-frame part")
    if tonal:
        source, tones = None, source if tones is None else _sum(source, tones)
    if source is None and tones is None:
        if tone_phi_factor is not None and flight.phi is None:
            raise ValueError("a phi factor on a phi-less flight-frame part needs a broadband part "
                             "on the phi grid")
        source, flight = flight, None
        conv_off = True
    else:
        conv_off = False
        source, flight = flight_grids(source, flight)
    source, tones = common_grids(source, tones, tone_phi_factor, expand_tones=False)
    if flight is not None and flight.phi is not None and source.phi is None:
        raise ValueError("the flight-frame part has a phi axis the broadband part lacks")
    o = chain.options
    path = chain.path
    obs = np.ascontiguousarray(np.asarray(positions, float).reshape(-1, 3))
    n_obs = obs.shape[0]
    h = float(np.asarray(heights, float).reshape(-1)[0]) if n_obs else 0.0
    energy = np.zeros(n_obs)
    peak = np.zeros(n_obs)
    if n_obs == 0:
        return energy, peak
    n = path.n
    te = path.t
    # per emission time, at the observers' common altitude (geometry.compute_geometry's definitions)
    g1 = compute_geometry(path, obs[:1], chain.atmosphere, chain.elevation, np.array([h]))
    c_bar = np.ascontiguousarray(g1.c_bar[:, 0])
    imp = sp.impedance_ratio(g1, chain.atmosphere)[:, 0] if o.impedance else np.ones(n)
    c_src = speed_of_sound(chain.atmosphere.temperature(chain.elevation + path.position[:, 2]))
    rot = np.ascontiguousarray(path.body_rotation())
    src = prepare_spectrum(source)
    has_tone = tones is not None
    tsrc = prepare_spectrum(tones) if has_tone else src[:2]
    tone_sep = has_tone and tones.phi is None and source.phi is not None
    has_flight = flight is not None
    fsrc = prepare_spectrum(flight) if has_flight else src[:2]
    flight_sep = has_flight and flight.phi is None and source.phi is not None
    t_fac = np.ones(2)
    if tone_sep or flight_sep:
        t_fac = np.ones(source.phi.size) if tone_phi_factor is None else np.asarray(tone_phi_factor, float)
    if has_tone:  # per emission time, the band range where the tones are non-zero
        nz = tsrc.reshape(n, -1, bands.N_BANDS).max(axis=1) > 0.0
        t_lo = np.where(nz.any(axis=1), np.argmax(nz, axis=1), 0).astype(np.int64)
        t_hi = np.where(nz.any(axis=1), bands.N_BANDS - np.argmax(nz[:, ::-1], axis=1), 0).astype(np.int64)
    else:
        t_lo = t_hi = np.zeros(n, np.int64)
    has_phi = source.phi is not None
    phi_grid = np.asarray(source.phi if has_phi else [0.0, 1.0], float)
    theta_grid = np.asarray(source.theta, float)
    conv = float(o.convective_exponent) if o.convective_amplification and not conv_off else 0.0

    shared = chain.prepare(obs)
    dummy = np.zeros((2, bands.N_BANDS), np.float32)
    if shared.abs_rows is not None:
        tab, dtab, nodes = shared.abs_rows[0]
        n_r = nodes.shape[1]
        l0 = np.log(nodes[:, 0])
        scale = (n_r - 1) / (np.log(nodes[:, -1]) - l0)
        ab = (tab, dtab, l0, scale, n_r, True)
    else:
        ab = (dummy, dummy, np.zeros(n), np.zeros(n), 2, False)
    if o.ground is not None:
        gt = chain.ground_table(shared, h)
        gr = (gt._rows, gt._drows, float(gt.lg_r[0]), float(gt.lg_r[1] - gt.lg_r[0]), gt.u.size,
              gt.lg_r.size, True)
    else:
        gr = (dummy, dummy, 0.0, 1.0, 2, 2, False)
    # ground-track direction per emission time (geometry.compute_geometry's lateral distance)
    lat = (o.ground == "air5662", *path.ground_track())

    if blocks is None:  # every step[i]-th sample for observer i
        step = np.asarray(step, dtype=np.int64).reshape(-1)
        blocks = [(np.nonzero(step == k)[0], _samples(n, int(k), te)[0]) for k in np.unique(step)]
    order = np.concatenate([np.asarray(b, np.int64) for b, _ in blocks])
    if not np.array_equal(np.sort(order), np.arange(n_obs)):
        raise ValueError("the observer blocks must cover every observer once")
    obs_sorted = np.ascontiguousarray(obs[order])
    e_sorted = np.empty(n_obs)
    p_sorted = np.empty(n_obs)
    jobs = []
    lo = 0
    for b, idx in blocks:
        hi = lo + len(b)
        idx = np.asarray(idx, np.int64)
        wts = trapezoid_weights(te[idx])
        jobs += [(i0, min(i0 + CHUNK, hi), idx, wts) for i0 in range(lo, hi, CHUNK)]
        lo = hi

    em = Emission(path.position, path.velocity, rot, c_src, c_bar, imp, *lat[1:])
    spec = Spectra(src, tsrc, t_lo, t_hi, fsrc, t_fac, theta_grid, phi_grid)
    tables = Tables(*ab[:5], *gr[:6], bands.A_WEIGHT_FACTOR)
    switches = Switches(float(o.r_ref), conv, bool(o.spreading), bool(o.doppler), has_tone, tone_sep,
                        has_flight, flight_sep, has_phi, ab[5], gr[6], lat[0])

    def run(job):
        i0, i1, idx, wts = job
        _exposure_chunk(obs_sorted[i0:i1], idx, wts, em, spec, tables, switches,
                        e_sorted[i0:i1], p_sorted[i0:i1])

    threads = chain.threads
    if threads > 1 and len(jobs) > 1:
        with ThreadPoolExecutor(max_workers=threads) as ex:
            list(ex.map(run, jobs))
    else:
        for job in jobs:
            run(job)
    energy[order] = e_sorted
    peak[order] = p_sorted
    return energy, peak
