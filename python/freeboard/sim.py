"""``simulate``: the time-domain simulation of a case, a pontoon or a bridge, by the one runner
(``fb_runner_create``, ``fb_runner_model``)."""

import ctypes

import numpy as np

from . import _lib
from .case import Case, _fspath


class SimResult:
    """The recorded time series of a run.

    Attributes: ``t`` [s] (rows,); ``channels``, a dict name -> array (rows,) of every channel
    of ``fb_run_channel_name`` (timeseries.csv's columns after ``t``, then ``Fz_exc`` and
    ``iterations``), SI units, radians, loads in the body frame; ``zeta`` (rows, cells) the
    cell elevations when asked for (``--cells``), else None; ``case_name``.
    """

    def __init__(self, t, channels, zeta, case_name):
        self.t, self.channels, self.zeta, self.case_name = t, channels, zeta, case_name

    def __getitem__(self, name):
        return self.t if name == "t" else self.channels[name]

    def __repr__(self):
        return f"SimResult('{self.case_name}', {len(self.t)} samples)"


class BridgeResult:
    """The recorded time series of a bridge run (a case with ``bridge.pontoons``).

    Attributes: ``t`` [s] (rows,); ``channels``, a dict name -> array (rows,) of every column
    of the bridge's timeseries.csv after ``t`` (``p01_eta3``, ``p01_Fz_deck``, ...,
    ``s01_My``, ...: each pontoon's motions and deck loads in its body frame, each girder
    station's section forces), SI units, radians; ``pontoons`` and ``stations`` (counts);
    ``case_name``.
    """

    def __init__(self, t, channels, pontoons, stations, case_name):
        self.t, self.channels, self.case_name = t, channels, case_name
        self.pontoons, self.stations = pontoons, stations

    def __getitem__(self, name):
        return self.t if name == "t" else self.channels[name]

    def __repr__(self):
        return (f"BridgeResult('{self.case_name}', {self.pontoons} pontoons, {self.stations} "
                f"stations, {len(self.t)} samples)")


def simulate(case_path=None, duration=None, dt=None, seed=None, cells=False, overrides=None,
             block=8192):
    """Runs ``freeboard simulate --no-baseline`` on a case file and returns its time series.

    ``case_path``: the case file (None: the embedded default); ``duration`` [s], ``dt`` [s]
    and ``seed`` as the command line's options; ``overrides``: a dict of further keys set as
    the case file would (``{"model.alpha": 1.3}``); ``cells=True`` also returns the cell
    elevations (one pontoon only). A single-pontoon case gives a :class:`SimResult`, a bridge
    case (``bridge.pontoons`` > 0) a :class:`BridgeResult`. Raises FreeboardError with the
    library's message (a case error, a run that diverges with its time named). Memory: the
    result plus one block of ``block`` rows.
    """
    _lib.require(_lib.HAS_SIM, "simulate")
    L = _lib.lib()
    with Case(case_path) as case:
        for key, value in (("simulation.duration", duration), ("simulation.dt", dt),
                           ("waves.seed", seed)):
            if value is not None:
                case._override(key, value)
        for key, value in (overrides or {}).items():
            case.set(key, value)
        name = case.name
        if cells and L.fb_flat_case_pontoon_count(case.handle) > 0:
            raise ValueError("cells=True is for one pontoon; a bridge case has none")

        # The one runner of the case, a pontoon or a bridge (no baseline).
        rd = L.fb_runner_def_default()
        rd.def_ = case.handle
        rd.case_path = _fspath(case_path, optional=True)
        rd.baseline = 0
        rd.cells = 1 if cells else 0
        rd.all_channels = 1
        runner = ctypes.c_void_p()
        msg, warnings = _lib.message_buffer(), _lib.message_buffer()
        status = L.fb_runner_create(ctypes.byref(rd), ctypes.byref(runner), msg, len(msg),
                                    warnings, len(warnings))
        _lib.raise_for(status, msg)
    try:
        t, data, names = _run_rows(L, runner, block, msg)
        pontoons = L.fb_runner_pontoon_count(runner)
        stations = L.fb_runner_station_count(runner)
        bridge = stations > 0  # a bridge has girder stations, a pontoon none
    finally:
        L.fb_runner_destroy(runner)
    if bridge:
        channels = {n: data[:, k].copy() for k, n in enumerate(names)}
        return BridgeResult(t, channels, pontoons, stations, name)
    channel_names = _lib.names(L.fb_run_channel_name, _lib.FB_RUN_CHANNELS)
    if names[: _lib.FB_RUN_CHANNELS] != channel_names:
        raise OSError("the freeboard library does not match this package (channel names)")
    channels = {n: data[:, k].copy() for k, n in enumerate(channel_names)}
    zeta = data[:, _lib.FB_RUN_CHANNELS:].copy() if cells else None
    return SimResult(t, channels, zeta, name)


def _run_rows(L, runner, block, msg):
    """The run with deck loads (``fb_runner_model``), its rows gathered in blocks of ``block``:
    (t, values (rows, width), the layout's channel names)."""
    stats, layout = ctypes.c_void_p(), ctypes.c_void_p()
    try:
        if L.fb_runner_stats_create(runner, ctypes.byref(stats)) != 0:
            raise MemoryError("out of memory for the run's statistics")
        if L.fb_runner_layout(runner, ctypes.byref(layout)) != 0:
            raise MemoryError("out of memory for the run's layout")
        width = L.fb_runner_width(runner)
        names = [L.fb_series_layout_channel(layout, k).contents.name.decode()
                 for k in range(width)]
        blocks = [np.empty((block, 1 + width))]
        fill = [0]
        row_bytes = width * ctypes.sizeof(ctypes.c_double)

        def on_row(user, row):
            r = row.contents
            if not r.values:
                return 0
            if fill[0] == block:
                blocks.append(np.empty((block, 1 + width)))
                fill[0] = 0
            out = blocks[-1]
            out[fill[0], 0] = r.t
            ctypes.memmove(out[fill[0], 1:].ctypes.data, r.values, row_bytes)
            fill[0] += 1
            return 0

        callback = _lib.RUNNER_ROW_FN(on_row)
        stopped = ctypes.c_int(0)
        status = L.fb_runner_model(runner, 0, stats, callback, None, ctypes.byref(stopped), msg,
                                   len(msg))
        _lib.raise_for(status, msg)
    finally:
        L.fb_series_layout_destroy(layout)
        L.fb_runner_stats_destroy(stats)
    blocks[-1] = blocks[-1][: fill[0]]
    data = np.concatenate(blocks)
    return data[:, 0].copy(), data[:, 1:], names
