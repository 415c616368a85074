"""Reconstruction of a flown trajectory from a flight recording (thesis §2.3, Table 2.2).

Inputs per sample (a :class:`model.io.flight_recording.Recording` or any object with its fields):
V from TAS, or from Mach and static temperature by eq. 2.1, V = c0 M √(Ts/T0), c0 = 340.29 m/s,
T0 = 288.15 K; γ = arcsin(V_y / V) (eq. 2.2); α = θ − γ (eq. 2.3) from the recorded pitch (else from the
lift curve); bank from the recorded roll (else 0); wind speed and direction (else none); configuration
and gear (recorded, or inferred from CAS, :func:`infer_configuration`); fuel flow and mass where present.

Outputs (Table 2.2): thrust T, drag D, lift L from the first two lines of eq. 2.14 with D = L / (L/D), the
lift-to-drag ratio of thesis Table 2.1 (``drag_model="table"``, as the thesis) or of the drag polar
(``"polar"``); ψ̇ from the third line.

Recorded states win over integrated ones unless the caller asks for the pure model (``integrate``, the
thesis's verification mode):

* **heading**: the recorded heading (true, or magnetic + the World Magnetic Model variation at the
  recording's position and date, :func:`model.localframe.magnetic_variation`, or a given variation).
  With a recorded bank angle it is fused with the integral of eq. 2.14's ψ̇ by a first-order
  complementary filter (Higgins 1975) of time constant ``heading_time_constant`` (default 3 s): the
  recorded heading is kept at periods longer than τ, the model's turn rate supplies the shorter ones
  (a bank bias β_φ turns into a heading bias of only about τ g β_φ / V, 0.2° for 0.5° at 70 m/s, where
  the open integral grows without bound). Without a recorded heading, eq. 2.14 is integrated from the
  first heading (from the recorded positions and wind when there are positions, else the runway heading).
* **altitude**: recorded; ``integrate`` ``"altitude"`` gives h0 + ∫V sin γ dt.
* **position**: recorded positions where present; ``"position"`` gives the dead-reckoned path.

The dead-reckoned path (ẋE = V cos γ sin ψ + wE, ẋN = V cos γ cos ψ + wN, eq. 2.14, trapezoidal rule) is
built in a local azimuthal-equidistant frame of the recording (:class:`model.localframe.LocalFrame`, true
north at its centre, the first position fix), with the meridian convergence of the projection applied to
the true directions, and transformed to latitude/longitude at the end; without positions it ends on the
ESSA runway 26 threshold. The Trajectory's ``x, y`` are the ESSA runway-frame coordinates (model.geo) when
the path passes within :data:`RUNWAY_FRAME_RADIUS` of the threshold (the frame of hushkit's noise chain),
else the east/north coordinates of the local frame (``parameters["frame"]`` says which).
Time derivatives V̇ and γ̇ are taken after a centred moving average of ``smooth`` seconds (1 Hz FDR data
are quantised; the thesis does not state its filter).

References
----------
[Thesis] Thoma, Chalmers licentiate thesis, §2.3, eq. 2.1-2.3, 2.14, Table 2.2.
[Higgins] W. T. Higgins, A comparison of complementary and Kalman filtering, IEEE Trans. Aerosp.
    Electron. Syst. AES-11 (1975) 321-325 (first-order complementary filter of a rate and an angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pyproj import Geod

from ..atmosphere import Atmosphere, isa_temperature
from ..constants import G0, KT
from ..errors import InputError
from ..io.flight_recording import final_approach_rows
from ..localframe import LocalFrame, magnetic_variation
from .aircraft import CONFIG_NAMES, Aircraft, load_aircraft
from .fuel import default_fuel_flow, thrust_bounds
from .speeds import tas_to_cas
from .trajectory import Trajectory

#: Reference speed of sound and temperature of thesis eq. 2.1.
C0_EQ21 = 340.29
T0_EQ21 = 288.15

#: Approach configuration sequence used for inference (CONF 1+F is a take-off setting, thesis §2.1).
APPROACH_SEQUENCE = (0, 1, 3, 4, 5)


def tas_from_mach(mach, static_temperature):
    """True airspeed from Mach number and static temperature, ``V = c0 M sqrt(Ts / T0)``.

    With ``c0 = 340.29 m/s`` and ``T0 = 288.15 K``.

    Parameters
    ----------
    mach : array_like
        Mach number [-], >= 0.
    static_temperature : array_like
        Static air temperature [K], > 0.

    Returns
    -------
    numpy.ndarray
        True airspeed [m/s], the broadcast shape.

    References
    ----------
    [Thoma2022] eq. (2.1).

    Examples
    --------
    >>> round(float(tas_from_mach(0.5, 288.15)), 3)
    170.145
    """
    return C0_EQ21 * np.asarray(mach, float) * np.sqrt(np.asarray(static_temperature, float) / T0_EQ21)


def flight_path_angle(vertical_speed, tas):
    """Air-relative flight-path angle ``gamma = arcsin(V_y / V)`` (the ratio clipped to [-1, 1]).

    Parameters
    ----------
    vertical_speed : array_like
        Vertical speed ``V_y`` [m/s], positive climbing.
    tas : array_like
        True airspeed ``V`` [m/s], > 0.

    Returns
    -------
    numpy.ndarray
        Flight-path angle [rad], in [-pi/2, pi/2], the broadcast shape.

    References
    ----------
    [Thoma2022] eq. (2.2).
    """
    return np.arcsin(np.clip(np.asarray(vertical_speed, float) / np.asarray(tas, float), -1.0, 1.0))


def infer_configuration(cas, aircraft: Aircraft, vfe=None, margin: float = 20 * KT):
    """Configuration index per sample when the recording has none.

    The most extended approach configuration (0, 1, 2, 3, FULL) whose placard speed VFE exceeds CAS by at
    least ``margin``: a crew extends the next configuration some way below its VFE; ``margin`` is a hushkit
    assumption (L), documented in docs/TRAJECTORY.md. Gear: down from CONF 3 on.

    Parameters
    ----------
    cas : array_like
        Calibrated airspeed [m/s], shape (n,).
    aircraft : Aircraft
        The aircraft whose VFE placards are used.
    vfe : array_like, optional
        Placard speeds [m/s CAS] overriding the aircraft's, one per configuration of ``CONFIG_NAMES``
        (6 values, e.g. the A320's for an A320 recording).
    margin : float, optional
        Speed margin below VFE [m/s] (default 20 kt).

    Returns
    -------
    index : numpy.ndarray of int
        Configuration index into ``CONFIG_NAMES`` (0, 1, 3, 4 or 5), shape (n,).
    gear_down : numpy.ndarray of bool
        Landing gear down (CONF 3 and FULL), shape (n,).

    References
    ----------
    [Thoma2022] §2.1 (CONF 1+F is a take-off setting).
    """
    v = np.asarray(cas, float)
    table = np.asarray(vfe, float) if vfe is not None else aircraft._table("vfe")
    idx = np.zeros(v.shape, int)
    for c in APPROACH_SEQUENCE[1:]:
        idx = np.where(v <= table[c] - margin, c, idx)
    return idx, idx >= 4


def config_from_angles(slat, flap, aircraft: Aircraft):
    """Nearest configuration index to recorded slat and flap angles.

    Nearest in (slat, flap) by the sum of squared differences; with the flap alone the slat-only CONF 1
    (flap 0, as CONF 0) is never chosen.

    Parameters
    ----------
    slat : array_like or None
        Recorded slat angle [rad], shape (n,), or None (flap only).
    flap : array_like
        Recorded flap angle [rad], shape (n,).
    aircraft : Aircraft
        The aircraft whose slat/flap settings define the configurations.

    Returns
    -------
    numpy.ndarray of int
        Configuration index into ``CONFIG_NAMES``, shape (n,).

    References
    ----------
    [DataSources] §1.3 (A321neo slat/flap angles).
    """
    fl = aircraft._table("flap")
    if slat is None:
        cand = np.array([0, 2, 3, 4, 5])
        d = np.abs(np.asarray(flap, float)[:, None] - fl[cand][None, :])
        return cand[np.argmin(d, axis=1)]
    sl = aircraft._table("slat")
    d = (np.asarray(slat, float)[:, None] - sl[None, :]) ** 2 + (np.asarray(flap, float)[:, None] - fl[None, :]) ** 2
    return np.argmin(d, axis=1)


def _smooth(a, n):
    if n < 2:
        return a
    k = np.ones(n) / n
    pad = n // 2
    return np.convolve(np.pad(a, (pad, n - 1 - pad), mode="edge"), k, mode="valid")


def _cumtrapz(y, t):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])


@dataclass(frozen=True)
class Reconstruction:
    """Result of :func:`reconstruct`: the reconstructed :class:`Trajectory`, the recorded values it is
    compared with, and a summary ``report`` (deviations, thrust/fuel-flow correlation)."""

    trajectory: Trajectory
    recorded_altitude: np.ndarray
    recorded_heading: np.ndarray | None
    recorded_x: np.ndarray | None
    recorded_y: np.ndarray | None
    report: dict


def final_approach_window(rec, height: float = 2000 * 0.3048, stop_height: float = 0.0):
    """Row indices of the final ``height`` of descent of a recording.

    From the last sample at least ``height`` above the touchdown altitude (the lowest altitude, its first
    occurrence) down to ``stop_height`` above it (0: to touchdown; 15.24 m = the 50 ft screen height of
    CS 25.125 excludes the flare, where ground effect, the flare manoeuvre and reverse thrust leave the
    point-mass model of eq. 2.14). Same as :func:`model.io.flight_recording.final_approach_rows` on
    ``rec.altitude``.

    Parameters
    ----------
    rec : Recording
        The recording (``altitude`` [m], shape (n,)).
    height : float, optional
        Height of the window above touchdown [m] (default 2000 ft = 609.6 m), > 0.
    stop_height : float, optional
        Height above touchdown where the window ends [m], >= 0.

    Returns
    -------
    start, stop : int
        Row slice ``start:stop`` of the window.

    Raises
    ------
    InputError
        No valid altitude, or no descent of ``height`` before the lowest point.

    References
    ----------
    [Thoma2022] eq. (2.14) (the point-mass model).
    """
    return final_approach_rows(rec.altitude, height, stop_height)


#: Time constant [s] of the heading complementary filter (hushkit choice: a turn-rate bias β contributes
#: β τ, white heading noise of σ is reduced to about σ √(Δt / 2τ), 0.41 σ at 1 Hz. On the synthetic
#: 10-minute recording of docs/TRAJECTORY.md (1° heading noise, 0.5° bank bias) 3 s gives a heading p95 of
#: 0.81°, within 0.1° of the minimum (0.73° at 5 s), with half the path error of 5 s (0.08 vs 0.17 km).
HEADING_TIME_CONSTANT = 3.0
#: Paths passing this close [m] to the ESSA runway 26 threshold get runway-frame x, y (model.geo).
RUNWAY_FRAME_RADIUS = 100e3
#: Recorded states that ``integrate`` may replace by the integrated model.
INTEGRABLE = ("heading", "altitude", "position")
#: Samples per block where a model is evaluated in blocks (bounded memory on long recordings).
BLOCK = 50_000
#: Mass limits [kg] for ``mass`` (same as the recording's mass_kg column).
MASS_RANGE = (1000.0, 700000.0)

_GEOD = Geod(ellps="WGS84")
_TWO_PI = 2 * math.pi


def _wrap(a):
    """Angle [rad] wrapped to (-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(a, float)))


def complementary_heading(psi_recorded, psi_rate, t, tau: float = HEADING_TIME_CONSTANT):
    """First-order complementary filter of a recorded heading and a modelled turn rate.

    ψ̂_k = a (ψ̂_{k−1} + Δψ_k) + (1 − a) ψ_rec,k,  a = τ / (τ + Δt),  Δψ_k = ½ (ψ̇_k + ψ̇_{k−1}) (t_k − t_{k−1}),
    started at ψ̂_0 = ψ_rec,0 (Higgins 1975). The recursion is run by ``scipy.signal.lfilter`` with ``a``
    of the median sample interval (recordings are uniformly sampled; the reader rejects gaps longer than
    ``max_gap``).

    Parameters
    ----------
    psi_recorded : array_like
        Recorded true heading [rad] (any wrapping; unwrapped here).
    psi_rate : array_like
        Turn rate ψ̇ [rad/s] (thesis eq. 2.14, third line).
    t : array_like
        Time [s], increasing.
    tau : float
        Time constant [s] > 0.

    Returns
    -------
    ndarray
        Fused heading [rad], in [0, 2π).

    References
    ----------
    [Higgins] (module docstring).
    """
    from scipy.signal import lfilter  # noqa: PLC0415 - scipy.signal is slow to import; only needed here

    t = np.asarray(t, float)
    rec = np.unwrap(np.asarray(psi_recorded, float))
    rate = np.asarray(psi_rate, float)
    dt = float(np.median(np.diff(t)))
    a = tau / (tau + dt)
    dpsi = np.concatenate([[0.0], 0.5 * (rate[1:] + rate[:-1]) * np.diff(t)])
    x = a * dpsi + (1 - a) * rec
    y, _ = lfilter([1.0], [1.0, -a], x, zi=[a * rec[0]])
    return np.mod(y, _TWO_PI)


def _stats(err, scale=1.0):
    """max, RMS, median and 95th percentile of |err| (NaN entries left out), times ``scale``."""
    e = np.abs(np.asarray(err, float))
    e = e[np.isfinite(e)] * scale
    if e.size == 0:
        return None
    return dict(max=float(e.max()), rms=float(np.sqrt(np.mean(e * e))), median=float(np.median(e)),
                p95=float(np.percentile(e, 95)), n=int(e.size))


def _dead_reckon(frame: LocalFrame, ve, vn, t, anchor_end: bool, iterations: int = 2):
    """∫ ground velocity (true east/north components) dt in ``frame`` [m], with the meridian convergence.

    A true direction ψ has the grid direction ψ − c (c: :meth:`LocalFrame.meridian_convergence`), so the
    grid components are (vE cos c − vN sin c, vN cos c + vE sin c); c is evaluated on the path of the
    previous iteration (on at most 2000 points, interpolated in time: c varies slowly along a path).
    """
    c = np.zeros(t.size)
    step = max(t.size // 2000, 1)
    for it in range(iterations + 1):
        ge = ve * np.cos(c) - vn * np.sin(c)
        gn = vn * np.cos(c) + ve * np.sin(c)
        e = _cumtrapz(ge, t)
        n = _cumtrapz(gn, t)
        if anchor_end:
            e, n = e - e[-1], n - n[-1]
        if it < iterations:
            idx = np.unique(np.concatenate([np.arange(0, t.size, step), [t.size - 1]]))
            c = np.interp(t, t[idx], frame.meridian_convergence(e[idx], n[idx]))
    return e, n, c


def _airborne_hint(t, v):
    ok = v >= 20.0
    s0, s1 = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(np.int8), [0]])) == 1), \
        np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(np.int8), [0]])) == -1)
    if s0.size == 0:
        return "no sample is airborne"
    j = int(np.argmax(s1 - s0))
    return f"the longest airborne part runs from t = {t[s0[j]]:g} s to {t[s1[j] - 1]:g} s"


def reconstruct(rec, aircraft: Aircraft | None = None, frame=None, drag_model: str = "table",
                smooth: float = 9.0, mass: float | None = None, vfe=None, config_margin: float = 20 * KT,
                fuel_flow=None, integrate=(), magnetic_variation_deg: float | None = None, date=None,
                heading_time_constant: float = HEADING_TIME_CONSTANT) -> Reconstruction:
    """Reconstruct thrust, drag, lift, heading, path, altitude and mass from a recording (thesis §2.3).

    Parameters
    ----------
    rec : Recording
        The recording (SI units, :mod:`model.io.flight_recording`).
    aircraft : Aircraft, optional
        Default: the A321neo.
    frame : RunwayFrame, optional
        Runway frame for the ``x, y`` of paths near it and for recordings without position (default ESSA 26).
    drag_model : {"table", "polar"}
        L/D of thesis Table 2.1 (as the thesis) or the drag polar.
    smooth : float
        Centred moving-average window [s] before V̇ and γ̇.
    mass : float, optional
        Initial mass [kg] when the recording has none (default: the Doc 29 reference landing mass).
    vfe, config_margin
        Configuration inference (:func:`infer_configuration`).
    fuel_flow : callable, optional
        Fuel-flow model when the recording has none (default engine deck or ICAO/BFFM2).
    integrate : iterable of {"heading", "altitude", "position"}
        States to take from the integrated model instead of the recording (thesis verification mode).
    magnetic_variation_deg : float, optional
        Magnetic variation [deg, east positive] for a magnetic heading; default: World Magnetic Model at
        the recording's position and date (``date`` or ``rec.date``).
    date : datetime.date, optional
        Date of the flight when the recording has none.
    heading_time_constant : float
        Time constant τ [s] of the heading complementary filter (0: the recorded heading as it is).

    Returns
    -------
    Reconstruction
        ``report`` holds the sources of each state, the frame, the magnetic variation and ``errors``:
        per quantity (path [km], heading, heading from eq. 2.14, track [deg], altitude [m], ground speed
        [kt]) the max, RMS, median and 95th percentile of the absolute deviation from the recording.

    References
    ----------
    Thesis §2.3, eq. 2.1-2.3, 2.14, Table 2.2; Higgins 1975 (complementary filter); WMM2025.
    """
    ac = aircraft or load_aircraft()
    if frame is None:
        from ..geo import FRAME as frame
    if drag_model not in ("table", "polar"):
        raise InputError("drag_model", f"{drag_model!r}; allowed: table, polar")
    integrate = tuple(integrate or ())
    bad = [s for s in integrate if s not in INTEGRABLE]
    if bad:
        raise InputError("--integrate", f"{', '.join(map(str, bad))}: allowed {', '.join(INTEGRABLE)}")
    if mass is not None and not (MASS_RANGE[0] <= float(mass) <= MASS_RANGE[1]):
        raise InputError("--mass", f"{mass:g} kg is outside {MASS_RANGE[0]:g} to {MASS_RANGE[1]:g} kg")
    if not (math.isfinite(heading_time_constant) and 0 <= heading_time_constant <= 600):
        raise InputError("--heading-time-constant", f"{heading_time_constant:g} s is outside 0 to 600 s")
    if not (math.isfinite(smooth) and 0 <= smooth <= 120):
        raise InputError("smooth", f"{smooth:g} s is outside 0 to 120 s")
    t = np.asarray(rec.time, float)
    n = t.size
    if n < 5:
        raise InputError("recording", f"{n} samples; need at least 5")
    line = getattr(rec, "line", lambda i: i + 2)
    dt_med = float(np.median(np.diff(t)))
    nsm = max(int(round(smooth / dt_med)), 1)
    h_rec = np.asarray(rec.altitude, float)
    dtemp = 0.0
    if rec.tas is not None:
        v = np.asarray(rec.tas, float)
    else:
        v = tas_from_mach(rec.mach, rec.sat)
    if rec.sat is not None:
        dtemp = float(np.clip(np.mean(rec.sat - isa_temperature(h_rec)), -40, 40))
    if np.any(v < 20.0):
        i = int(np.flatnonzero(v < 20.0)[0])
        raise InputError("tas_kt", f"airspeed below 20 m/s (39 kt) on line {line(i)} (t = {t[i]:g} s): the point-mass "
                                   f"model needs the airborne part; {_airborne_hint(t, v)}. Select it with "
                                   "--start/--end, or use --final-approach (the last 2000 ft to touchdown)")
    atm = Atmosphere(delta_isa=dtemp)
    st = atm.state(np.clip(h_rec, -900, 19000))
    vy = rec.vertical_speed if rec.vertical_speed is not None else np.gradient(h_rec, t)
    gamma = flight_path_angle(vy, v)  # eq. 2.2
    bank = np.zeros(n) if rec.roll is None else np.asarray(rec.roll, float)
    cas = tas_to_cas(v, st.pressure, st.temperature)
    mach = v / st.speed_of_sound
    if rec.config is not None:
        idx = ac.config_index(rec.config)
        gear = idx >= 4
    elif rec.flap is not None:
        idx = config_from_angles(rec.slat, rec.flap, ac)
        gear = idx >= 4
    else:
        idx, gear = infer_configuration(cas, ac, vfe, config_margin)
    if rec.gear is not None:
        gear = np.asarray(rec.gear, bool)
    n_eng = ac.n_engines
    ff = None
    if rec.fuel_flow is not None:
        ff = np.asarray(rec.fuel_flow, float)
    elif rec.fuel_flow_per_engine is not None:
        ff = np.asarray(rec.fuel_flow_per_engine, float) * n_eng
    if rec.mass is not None:
        m = np.asarray(rec.mass, float)
    else:
        m0 = float(mass) if mass is not None else ac.reference_landing_mass
        m = m0 - (_cumtrapz(ff, t) if ff is not None else np.zeros(n))
        if np.any(m < MASS_RANGE[0]):
            raise InputError("--mass", f"the mass {m0:g} kg less the recorded fuel burn falls below "
                                       f"{MASS_RANGE[0]:g} kg")
    w = m * G0
    # wind (air velocity east/north) and its rate of change
    if rec.wind_speed is not None and rec.wind_dir is not None:
        we = -rec.wind_speed * np.sin(rec.wind_dir)
        wn = -rec.wind_speed * np.cos(rec.wind_dir)
    else:
        we = wn = np.zeros(n)
    dwe = np.gradient(_smooth(we, nsm), t)
    dwn = np.gradient(_smooth(wn, nsm), t)
    has_pos = rec.lat is not None and rec.lon is not None
    # local frame of the recording: centred on the first fix, else on the runway threshold
    if has_pos:
        lf = LocalFrame(rec.lat[0], rec.lon[0])
        e_rec, n_rec = lf.from_wgs84(rec.lat, rec.lon)
    else:
        lf = LocalFrame(frame.threshold_lat, frame.threshold_lon)
        e_rec = n_rec = None
    # recorded heading (magnetic -> true)
    var_src, var = None, None
    if rec.heading_true is not None:
        psi_rec = np.mod(np.asarray(rec.heading_true, float), _TWO_PI)
    elif rec.heading_magnetic is not None:
        if magnetic_variation_deg is not None:
            if not (math.isfinite(magnetic_variation_deg) and abs(magnetic_variation_deg) <= 180):
                raise InputError("--magnetic-variation", f"{magnetic_variation_deg:g} deg is outside -180 to 180")
            var = np.full(n, math.radians(magnetic_variation_deg))
            var_src = "given"
        else:
            day = date or getattr(rec, "date", None)
            if day is None:
                raise InputError("--magnetic-variation",
                                 "the recording's heading is magnetic (heading_mag_deg) and its date is unknown: "
                                 "give the variation with --magnetic-variation DEG (east positive), or the date "
                                 "with --date YYYY-MM-DD or a utc column, for the World Magnetic Model")
            step = max(n // 100, 1)
            k = np.unique(np.concatenate([np.arange(0, n, step), [n - 1]]))
            if has_pos:
                la, lo = rec.lat[k], rec.lon[k]
                var_src = f"World Magnetic Model 2025 on {day} along the recorded positions"
            else:
                la, lo = np.full(k.size, frame.threshold_lat), np.full(k.size, frame.threshold_lon)
                var_src = (f"World Magnetic Model 2025 on {day} at the {frame.airport.icao} {frame.runway} "
                           "threshold (no recorded position)")
            var = np.interp(t, t[k], np.unwrap(magnetic_variation(la, lo, h_rec[k], day)))
        psi_rec = np.mod(np.asarray(rec.heading_magnetic, float) + var, _TWO_PI)
    else:
        psi_rec = None
    # first heading when none is recorded: from the recorded ground velocity less the wind
    if psi_rec is not None:
        psi0 = float(psi_rec[0])
    elif has_pos and n >= 3:
        k = min(n, 6)
        c0 = lf.meridian_convergence(e_rec[:k], n_rec[:k])
        ge, gn = np.gradient(e_rec[:k], t[:k]), np.gradient(n_rec[:k], t[:k])
        te, tn = ge * np.cos(c0) + gn * np.sin(c0), gn * np.cos(c0) - ge * np.sin(c0)  # grid -> true
        psi0 = float(np.arctan2(np.mean(te - we[:k]), np.mean(tn - wn[:k])))
    else:
        psi0 = float(frame.landing_bearing)
    psi_ref = psi_rec if psi_rec is not None else np.full(n, psi0)
    vdot = np.gradient(_smooth(v, nsm), t)
    gdot = np.gradient(_smooth(gamma, nsm), t)
    along = dwe * np.sin(psi_ref) + dwn * np.cos(psi_ref)
    ax, ay, az = np.cos(gamma) * along, -np.sin(gamma) * along, dwe * np.cos(psi_ref) - dwn * np.sin(psi_ref)
    # eq. 2.14 lines 1-2:  T cos α − D = m V̇ + W sin γ + m ẇx' ;  (T sin α + L) cos φ = m V γ̇ + W cos γ + m ẇy'
    a_rhs = m * vdot + w * np.sin(gamma) + m * ax
    b_rhs = (m * v * gdot + w * np.cos(gamma) + m * ay) / np.cos(bank)
    q = 0.5 * st.density * v * v
    qs = q * ac.wing_area
    if rec.pitch is not None:
        alpha = np.asarray(rec.pitch, float) - gamma  # eq. 2.3
    else:
        alpha = ac.alpha_from_cl(b_rhs / qs, idx, mach)
    for _ in range(4):
        if drag_model == "table":
            ld = ac.lift_to_drag_table(idx, gear)
            # [cos α, −1/LD; sin α, 1] [T; L] = [A; B]
            det = np.cos(alpha) + np.sin(alpha) / ld
            thrust = (a_rhs + b_rhs / ld) / det
            lift = b_rhs - thrust * np.sin(alpha)
            drag = lift / ld
        else:
            lift = b_rhs - (0.0 if _ == 0 else thrust * np.sin(alpha))
            drag = qs * ac.drag_coefficient(lift / qs, idx, gear)
            thrust = (a_rhs + drag) / np.cos(alpha)
        if rec.pitch is None:
            alpha = ac.alpha_from_cl(lift / qs, idx, mach)
    normal = thrust * np.sin(alpha) + lift
    # eq. 2.14 line 3: the turn rate, integrated (thesis) and fused with the recorded heading
    psidot = (normal * np.sin(bank) - m * az) / (m * v * np.cos(gamma))
    psi_int = np.mod(psi0 + _cumtrapz(psidot, t), _TWO_PI)
    if psi_rec is None or "heading" in integrate:
        psi, psi_src = psi_int, "integrated (eq. 2.14)"
    elif rec.roll is not None and heading_time_constant > 0:
        psi = complementary_heading(psi_rec, psidot, t, heading_time_constant)
        psi_src = f"recorded, fused with eq. 2.14 (complementary filter, tau = {heading_time_constant:g} s)"
    else:
        psi, psi_src = psi_rec, "recorded"
    # altitude
    h_int = h_rec[0] + _cumtrapz(v * np.sin(gamma), t)
    h_out, h_src = (h_int, "integrated (V sin gamma)") if "altitude" in integrate else (h_rec, "recorded")
    # dead reckoning in the local frame (true north), then lat/lon
    ve = v * np.cos(gamma) * np.sin(psi) + we
    vn = v * np.cos(gamma) * np.cos(psi) + wn
    e_dr, n_dr, conv = _dead_reckon(lf, ve, vn, t, anchor_end=not has_pos)
    lat_dr, lon_dr = lf.to_wgs84(e_dr, n_dr)
    if has_pos and "position" not in integrate:
        lat, lon, pos_src = np.asarray(rec.lat, float), np.asarray(rec.lon, float), "recorded"
    elif has_pos:
        lat, lon, pos_src = lat_dr, lon_dr, "dead-reckoned from the first fix"
    else:
        lat, lon = lat_dr, lon_dr
        pos_src = f"dead-reckoned, ending on the {frame.airport.icao} {frame.runway} threshold (no recorded position)"
    _, _, d_thr = _GEOD.inv(np.full(n, frame.threshold_lon), np.full(n, frame.threshold_lat), lon, lat)
    if np.min(d_thr) <= RUNWAY_FRAME_RADIUS:
        x, y = frame.from_wgs84(lat, lon)
        z = h_out - frame.elevation
        frame_name = f"{frame.airport.icao} runway {frame.runway} frame (model.geo)"
    else:
        x, y = lf.from_wgs84(lat, lon)
        z = np.array(h_out, float)
        frame_name = (f"local azimuthal equidistant east/north centred on {lf.lat0:.6f}, {lf.lon0:.6f}; "
                      "z above mean sea level")
    if ff is None:
        # evaluated in blocks: the engine-deck interpolation needs about 2 kB of temporaries per point
        model = fuel_flow or default_fuel_flow()
        fpe = np.maximum(thrust / n_eng, 0)
        ff = n_eng * np.concatenate([np.asarray(model(fpe[k:k + BLOCK], mach[k:k + BLOCK], h_out[k:k + BLOCK],
                                                      dtemp), float).reshape(-1)
                                     for k in range(0, n, BLOCK)])
    m_int = m[0] - _cumtrapz(ff, t)
    idle, tmax = thrust_bounds(ac, cas, mach, h_rec, atm)
    pitch = np.asarray(rec.pitch, float) if rec.pitch is not None else gamma + alpha
    gs = np.hypot(ve, vn)
    traj = Trajectory(
        t=t - t[0], x=x, y=y, z=z, h_msl=h_out, lat=lat, lon=lon, tas=v,
        ground_speed=gs, mach=mach, cas=cas, gamma=gamma, psi=psi,
        track=np.mod(np.arctan2(ve, vn), _TWO_PI), bank=bank, alpha=alpha, pitch=pitch,
        slat=ac.table("slat", idx), flap=ac.table("flap", idx),
        config=np.array([CONFIG_NAMES[i] for i in idx], dtype=object), gear_down=np.asarray(gear, bool),
        thrust=thrust, thrust_per_engine=thrust / n_eng, n_engines=n_eng, lift=lift, drag=drag,
        fuel_flow=ff, mass=m_int, atmosphere=atm, distance=_cumtrapz(gs, t), thrust_idle=idle,
        thrust_max=tmax, cl=lift / qs, wind_east=we, wind_north=wn, procedure="reconstruction",
        fuel_flow_installed=True,
        parameters=dict(source=getattr(rec, "source", ""), drag_model=drag_model, smooth_s=smooth,
                        time_offset_s=float(t[0]), frame=frame_name))
    # deviations from the recording
    dz = h_int - h_rec
    errors = dict(altitude_m=_stats(dz))
    report = dict(
        n_points=n, duration_s=float(t[-1] - t[0]), drag_model=drag_model, frame=frame_name,
        heading_source=psi_src, altitude_source=h_src, position_source=pos_src,
        altitude_deviation_max_m=float(np.max(np.abs(dz))), altitude_deviation_final_m=float(dz[-1]),
        thrust_mean_kN=float(np.mean(thrust) / 1e3), thrust_min_kN=float(np.min(thrust) / 1e3),
        thrust_max_kN=float(np.max(thrust) / 1e3),
        configurations=sorted(set(CONFIG_NAMES[i] for i in idx), key=CONFIG_NAMES.index),
        configuration_source="recorded" if (rec.config is not None or rec.flap is not None) else "inferred",
    )
    if var is not None:
        report.update(magnetic_variation_deg=float(np.degrees(np.median(_wrap(var)))),
                      magnetic_variation_source=var_src)
    if psi_rec is not None:
        dpsi = _wrap(psi - psi_rec)
        errors["heading_deg"] = _stats(np.degrees(dpsi))
        errors["heading_eq214_deg"] = _stats(np.degrees(_wrap(psi_int - psi_rec)))
        report.update(heading_deviation_max_deg=float(np.degrees(np.max(np.abs(dpsi)))),
                      heading_deviation_final_deg=float(np.degrees(dpsi[-1])))
    rx = ry = None
    if has_pos:
        _, _, dp = _GEOD.inv(lon_dr, lat_dr, rec.lon, rec.lat)
        errors["path_km"] = _stats(dp, 1e-3)
        report.update(path_deviation_max_m=float(np.max(dp)), path_deviation_final_m=float(dp[-1]))
        rx, ry = frame.from_wgs84(rec.lat, rec.lon)
        # recorded ground velocity from the positions (grid -> true with the convergence)
        ge, gn = np.gradient(e_rec, t), np.gradient(n_rec, t)
        c_rec = np.interp(t, t, conv)
        te, tn = ge * np.cos(c_rec) + gn * np.sin(c_rec), gn * np.cos(c_rec) - ge * np.sin(c_rec)
        gs_pos = np.hypot(te, tn)
        trk_rec = np.where(gs_pos > 1.0, np.arctan2(te, tn), np.nan)
        errors["track_deg"] = _stats(np.degrees(_wrap(np.arctan2(ve, vn) - trk_rec)))
    else:
        gs_pos = None
    gs_rec = getattr(rec, "ground_speed", None)
    gs_cmp = gs_rec if gs_rec is not None else gs_pos
    if gs_cmp is not None:
        errors["ground_speed_kt"] = _stats((gs - gs_cmp) / KT)
    report["errors"] = {k: v for k, v in errors.items() if v is not None}
    if rec.mass is not None and (rec.fuel_flow is not None or rec.fuel_flow_per_engine is not None):
        report.update(mass_deviation_final_kg=float(m_int[-1] - m[-1]))
    if rec.fuel_flow is not None or rec.fuel_flow_per_engine is not None:
        if np.std(thrust) > 0 and np.std(ff) > 0:
            report.update(thrust_fuel_flow_pearson_r=float(np.corrcoef(thrust, ff)[0, 1]))
    report["warnings"] = list(getattr(rec, "warnings", ()))
    return Reconstruction(trajectory=traj, recorded_altitude=h_rec, recorded_heading=psi_rec,
                          recorded_x=rx, recorded_y=ry, report=report)
