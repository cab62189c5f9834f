"""Loading the freeboard shared library and declaring the C signatures used (ctypes).

The library is looked for, in this order:

1. the file named by the environment variable ``FREEBOARD_LIBRARY``;
2. next to the package and in the directories above it (the installed layout:
   ``<prefix>/lib/python3/dist-packages/freeboard`` finds ``<prefix>/lib/libfreeboard.so``);
3. the build trees of a source checkout (``<repo>/build*/``, newest first), the package
   being ``<repo>/python/freeboard``;
4. the system's search path (``ctypes.util.find_library("freeboard")``).
"""

import ctypes
import ctypes.util
import os
import sys
from pathlib import Path

import numpy as np

# Status codes of include/freeboard/status.h.
FB_OK = 0
STATUS_NAMES = {
    -1: "FB_ERR_INVALID",
    -2: "FB_ERR_PARSE",
    -3: "FB_ERR_IO",
    -4: "FB_ERR_NOMEM",
    -5: "FB_ERR_UNSUPPORTED",
    -6: "FB_ERR_NUMERIC",
}

# Feature bits of include/freeboard/flat.h.
HAS_CASE = 1
HAS_WAVES = 2
HAS_SIM = 4

MSG_SIZE = 4096

if sys.platform == "win32":
    _NAMES = ("libfreeboard.dll", "freeboard.dll")
elif sys.platform == "darwin":
    _NAMES = ("libfreeboard.dylib", "libfreeboard.0.2.dylib")
else:
    _NAMES = ("libfreeboard.so", "libfreeboard.so.0.2")


class FreeboardError(RuntimeError):
    """An error reported by the freeboard library.

    Attributes: ``status`` (the library's negative status code), ``status_name`` (for example
    ``"FB_ERR_PARSE"``) and ``message`` (the library's message, e.g. ``"case.yml:3:5: ..."``).
    """

    def __init__(self, status, message):
        self.status = status
        self.status_name = STATUS_NAMES.get(status, str(status))
        self.message = message
        super().__init__(message if message else self.status_name)


class FreeboardValueError(FreeboardError, ValueError):
    """A value the library refused (FB_ERR_INVALID, FB_ERR_PARSE)."""


class FreeboardIOError(FreeboardError, OSError):
    """A file the library could not read or write (FB_ERR_IO)."""


def raise_for(status, msg_buffer, what=None):
    """Raises the exception for a non-zero status, carrying the library's message."""
    if status == FB_OK:
        return
    message = msg_buffer.value.decode("utf-8", "replace") if msg_buffer is not None else ""
    if not message:
        message = lib().fb_status_str(status).decode()
    if what:
        message = f"{what}: {message}"
    if status in (-1, -2):
        raise FreeboardValueError(status, message)
    if status == -3:
        raise FreeboardIOError(status, message)
    raise FreeboardError(status, message)


def message_buffer():
    """A buffer for the library's messages."""
    return ctypes.create_string_buffer(MSG_SIZE)


def _candidates():
    env = os.environ.get("FREEBOARD_LIBRARY")
    if env:
        yield Path(env)
    here = Path(__file__).resolve().parent
    for directory in [here, *list(here.parents)[:4]]:
        for name in _NAMES:
            yield directory / name
    repo = here.parent.parent
    builds = sorted(repo.glob("build*/"), key=lambda p: p.stat().st_mtime, reverse=True)
    for build in builds:
        for name in _NAMES:
            yield build / name
    found = ctypes.util.find_library("freeboard")
    if found:
        yield Path(found)


_LIB = None


def lib():
    """The loaded library (loaded and declared on first use)."""
    global _LIB
    if _LIB is None:
        env = os.environ.get("FREEBOARD_LIBRARY")
        if env and not Path(env).is_file():
            raise OSError(f"FREEBOARD_LIBRARY names '{env}', which is not a file")
        tried = []
        for path in _candidates():
            if not (path.is_file() or path.name == str(path)):
                continue
            try:
                handle = ctypes.CDLL(str(path))
            except OSError as err:
                tried.append(f"{path}: {err}")
                continue
            _declare(handle)
            _LIB = handle
            break
        else:
            raise OSError(
                "cannot find the freeboard shared library: set FREEBOARD_LIBRARY to its path"
                + ("; tried " + "; ".join(tried) if tried else "")
            )
    return _LIB


def features():
    """The FB_FLAT_HAS_* bits of the loaded library."""
    return lib().fb_flat_features()


def require(bit, what):
    """Raises FreeboardError (FB_ERR_UNSUPPORTED) when the library lacks a feature."""
    if not features() & bit:
        raise FreeboardError(
            -5,
            f"{what} needs a freeboard library built with libyaml and FFTW; this one was built "
            "with FB_CORE_ONLY (deck, harmonic and readers only)",
        )


# ---- ctypes helpers ----------------------------------------------------------------------

c_double_p = ctypes.POINTER(ctypes.c_double)
c_int_p = ctypes.POINTER(ctypes.c_int)
c_long_p = ctypes.POINTER(ctypes.c_long)
c_void_pp = ctypes.POINTER(ctypes.c_void_p)


class RunnerDef(ctypes.Structure):
    """fbRunnerDef (runner.h): what the one runner of a case is made from."""
    _fields_ = [("def_", ctypes.c_void_p), ("case_path", ctypes.c_char_p),
                ("baseline", ctypes.c_int), ("side_by_side", ctypes.c_int),
                ("cells", ctypes.c_int), ("all_channels", ctypes.c_int)]


class RunnerRow(ctypes.Structure):
    """fbRunnerRow (runner.h): a step as the runner's time loop hands it on."""
    _fields_ = [("t", ctypes.c_double), ("values", c_double_p), ("step", ctypes.c_long),
                ("steps", ctypes.c_long), ("sim", ctypes.c_void_p),
                ("bridge", ctypes.c_void_p)]


class SeriesChannel(ctypes.Structure):
    """fbSeriesChannel (series.h): a channel of a layout."""
    _fields_ = [("name", ctypes.c_char_p), ("quantity", ctypes.c_char_p),
                ("units", ctypes.c_char_p), ("long_name", ctypes.c_char_p),
                ("dim", ctypes.c_int), ("index", ctypes.c_int)]


# fbRunnerRowFn: (user, row) -> non-zero to stop.
RUNNER_ROW_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.POINTER(RunnerRow))


def dptr(array):
    """A double* to a C-contiguous float64 NumPy array (None for None)."""
    if array is None:
        return None
    return array.ctypes.data_as(c_double_p)


def iptr(array):
    """An int* to a C-contiguous intc NumPy array (None for None)."""
    if array is None:
        return None
    return array.ctypes.data_as(c_int_p)


def as_doubles(value, name):
    """A C-contiguous float64 copy-if-needed of an array-like, with a clear error."""
    try:
        array = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise TypeError(f"{name} must be an array of numbers: {err}") from None
    return array


def _declare(L):
    """Declares the signatures used (argtypes and restype)."""
    d, i, l, p, s, sz = (
        ctypes.c_double,
        ctypes.c_int,
        ctypes.c_long,
        ctypes.c_void_p,
        ctypes.c_char_p,
        ctypes.c_size_t,
    )
    sigs = {
        "fb_status_str": (s, [i]),
        "fb_flat_features": (i, []),
        "fb_flat_version": (s, []),
        "fb_flat_deck_value_name": (s, [i]),
        "fb_flat_deck_defaults": (None, [c_double_p]),
        "fb_flat_deck_create": (i, [c_double_p, c_void_pp, s, sz]),
        "fb_deck_destroy": (None, [p]),
        "fb_flat_deck_cell_count": (i, [p]),
        "fb_flat_deck_cells": (
            None,
            [p, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p, c_int_p],
        ),
        "fb_deck_draft": (d, [p]),
        "fb_deck_freeboard": (d, [p]),
        "fb_flat_loads_name": (s, [i]),
        "fb_flat_deck_loads": (
            i,
            [p, l, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p, s, sz],
        ),
        "fb_flat_motions_read": (i, [s, i, s, c_void_pp, s, sz]),
        "fb_flat_motions_shape": (None, [p, c_int_p, c_int_p]),
        "fb_flat_motions_copy": (None, [p, c_double_p, c_double_p, c_double_p, c_double_p]),
        "fb_motions_destroy": (None, [p]),
        "fb_frame_parse": (i, [s, c_int_p]),
        "fb_frame_motion_to_body": (None, [i, c_double_p, c_double_p]),
        "fb_frame_load_from_body": (None, [i, c_double_p, c_double_p]),
        "fb_second_derivative": (i, [i, c_double_p, c_double_p, c_double_p]),
        "fb_flat_forces_read": (i, [s, s, i, i, c_void_pp, s, sz]),
        "fb_flat_forces_count": (l, [p]),
        "fb_flat_forces_copy": (None, [p, c_double_p, c_double_p]),
        "fb_forces_destroy": (None, [p]),
        "fb_flat_fit_name": (s, [i]),
        "fb_flat_harmonic_fit": (i, [c_double_p, c_double_p, c_double_p, l, c_double_p,
                                     c_double_p, s, sz]),
    }
    optional = {
        "fb_flat_case_load": (i, [s, c_void_pp, s, sz]),
        "fb_flat_case_destroy": (None, [p]),
        "fb_flat_case_name": (s, [p]),
        "fb_flat_case_set": (i, [p, s, d, s, sz]),
        "fb_case_set": (i, [p, s, s, s, sz]),
        "fb_flat_deck_from_case": (i, [p, c_void_pp, s, sz]),
        "fb_flat_waves_create": (i, [p, s, d, c_void_pp, s, sz]),
        "fb_waves_destroy": (None, [p]),
        "fb_waves_max_dt": (d, [p]),
        "fb_waves_repeat_period": (d, [p]),
        "fb_wave_field_create": (i, [p, i, c_double_p, c_double_p, c_double_p, i, c_void_pp, s,
                                     sz]),
        "fb_wave_field_destroy": (None, [p]),
        "fb_wave_field_elevation": (None, [p, d, c_double_p]),
        "fb_wave_field_record": (i, [p, d, d, i, c_double_p, s, sz]),
        "fb_run_channel_name": (s, [i]),
        "fb_flat_case_pontoon_count": (i, [p]),
        "fb_runner_def_default": (RunnerDef, []),
        "fb_runner_create": (i, [ctypes.POINTER(RunnerDef), c_void_pp, s, sz, s, sz]),
        "fb_runner_destroy": (None, [p]),
        "fb_runner_pontoon_count": (i, [p]),
        "fb_runner_station_count": (i, [p]),
        "fb_runner_width": (i, [p]),
        "fb_runner_layout": (i, [p, c_void_pp]),
        "fb_series_layout_count": (i, [p]),
        "fb_series_layout_channel": (ctypes.POINTER(SeriesChannel), [p, i]),
        "fb_series_layout_destroy": (None, [p]),
        "fb_runner_stats_create": (i, [p, c_void_pp]),
        "fb_runner_stats_destroy": (None, [p]),
        "fb_runner_model": (i, [p, i, p, RUNNER_ROW_FN, p, c_int_p, s, sz]),
        "fb_flat_series_read": (i, [s, c_void_pp, s, sz]),
        "fb_flat_series_shape": (None, [p, c_long_p, c_int_p]),
        "fb_flat_series_name": (s, [p, i]),
        "fb_flat_series_copy": (None, [p, c_double_p, c_double_p]),
        "fb_flat_series_destroy": (None, [p]),
    }
    for name, (restype, argtypes) in sigs.items():
        fn = getattr(L, name)
        fn.restype = restype
        fn.argtypes = argtypes
    for name, (restype, argtypes) in optional.items():
        fn = getattr(L, name, None)
        if fn is not None:
            fn.restype = restype
            fn.argtypes = argtypes


# Constants mirrored from flat.h (checked against the library's name tables at import of the
# modules that use them).
FB_FLAT_DECK_VALUES = 17
FB_FLAT_LOADS = 14
FB_FLAT_HARMONIC_VALUES = 9
FB_FLAT_FIT_VALUES = 40
FB_RUN_CHANNELS = 22
FB_RUN_WRITTEN = 20


def names(fn, count):
    """The names a library table gives for indices 0..count-1 (checking that count is right)."""
    out = [fn(k).decode() for k in range(count)]
    if fn(count) is not None:
        raise OSError("the freeboard library does not match this package (a name table grew)")
    return out
