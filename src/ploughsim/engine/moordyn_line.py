r"""Dynamic lumped-mass towline between the plough bridle point and the vessel tow point.

:class:`DynamicTowline` wraps MoorDyn v2 (MoorDyn-C through its Python module) [1]_ [2]_: the
line is cut into :math:`N` equal segments of unstretched length :math:`l = L/N`, with the mass,
weight, buoyancy and added mass lumped at the :math:`N+1` nodes. Each segment is a
Kelvin-Voigt bar (axial stiffness :math:`EA`, internal damping :math:`BA`, tension only);
hydrodynamic loads follow Morison's equation in still water, with normal and tangential drag
and added-mass coefficients on the node velocities; seabed contact is a vertical
spring-damper per node (``kbot`` [Pa/m], ``cbot`` [Pa s/m], per unit of projected area
:math:`d\,l`) with a velocity-regularised Coulomb friction. Both ends are MoorDyn ``Coupled``
points: their motion is prescribed (vessel end from the vessel, plough end at the bridle) and
MoorDyn returns the line's forces on them. MoorDyn integrates with explicit RK2 at its internal
step ``dtM``, sub-stepping each coupling step.

Frames. World frame as :mod:`ploughsim.model.towline`: x forward (tow direction), y to port,
z up, with the datum z = 0 at the seabed under the plough. MoorDyn puts its free surface at
z = 0 and its flat seabed at z = -``water_depth``, so

.. math:: \mathbf r_{MoorDyn} = \mathbf r_{ploughsim} - (0, 0, h_{water}),

applied on every position passed in and undone on every position read back (forces and
velocities need no shift). The seabed is flat and level with the datum.

Initial condition. By default (``initial_shape="relaxed"``) MoorDyn 2's own stationary
initial-condition solver runs at ``Init`` (options ``threshIC`` = 1e-5, ``TmaxIC`` = 100 s,
``dtIC`` = 0.5 s; ``ICgenDynamic`` 0), starting from MoorDyn's internal catenary; it converges
to the equilibrium of the *discrete* chain in about 0.1 s of wall time, within 0.1 % of the
MoorPy [3]_ catenary tensions for a suspended line. ``initial_shape="catenary"`` instead
calls ``Init_NoIC`` and overwrites the state through MoorDyn's state file
(``SaveState``/``LoadState``, the route MoorDyn documents for MoorPy initial conditions),
putting the interior nodes at rest on the MoorPy catenary. That is *not* an equilibrium of the
lumped-mass chain for a taut wire: each straight segment is shorter than the catenary arc it
replaces by about :math:`l(\kappa l)^2/24`, comparable to the elastic strain
:math:`T/EA \approx 5\cdot 10^{-4}`, so the run starts some 20 % off in tension and rings
for tens of seconds. The MoorPy end forces are recorded in :attr:`catenary_force_on_plough`
and :attr:`catenary_force_on_vessel` for comparison either way.

Coupling. Staggered, one exchange behind: :meth:`DynamicTowline.step` receives the end
positions and velocities at the start of the coupling step, MoorDyn moves the ends along those
velocities over the step, and the force it returns is the line force at the end of the step.
That force is meant to be applied by the engine during its *next* step.

Seabed. Flat and level at z = 0 unless a :class:`SeafloorGrid` is given: then MoorDyn's 3-D
seafloor (option ``SeafloorFile``) is written from the deck's terrain on a grid over the
ground the line will cover, and the line rests on sloped beds, sandwaves and features as the
plough does (bilinear between grid points). The MoorPy initial shape still assumes a flat
bed, so on an uneven bed use the default ``relaxed`` start, which settles on the grid.

Assumptions: still water (no current, no waves), no bending stiffness, line fully submerged
(keep the vessel tow point below the free surface, or accept MoorDyn's treatment of nodes
above water), coupled ends massless.

References
----------
.. [1] M. Hall, A. Goupee, "Validation of a lumped-mass mooring line model with DeepCwind
   semisubmersible model test data", *Ocean Engineering* 104, 590-603, 2015,
   doi:10.1016/j.oceaneng.2015.05.035.
.. [2] MoorDyn v2 documentation, https://moordyn.readthedocs.io (input file format, options
   ``dtM``, ``WtrDpth``, ``kBot``, ``cBot``, ``FrictionCoefficient``, ``FricDamp``,
   ``StatDynFricScale``, ``writeLog``; state files).
.. [3] M. Hall et al., *MoorPy: Quasi-Static Mooring Analysis in Python*, NREL, 2021,
   doi:10.11578/dc.20210726.1.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import functools
import glob
import math
import os
import shutil
import struct
import sys
import tempfile
from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike

from ploughsim.model.dynamic_towline import SeafloorGrid, Vector, default_internal_step

GRAVITY = 9.81

_LIBC = ctypes.CDLL(None)

#: ``int MoorDyn_Step(MoorDyn system, const double* x, const double* xd, double* f,
#: double* t, double* dt)`` of MoorDyn's C API [2]_, every argument passed as an address.
_STEP_PROTOTYPE = ctypes.CFUNCTYPE(ctypes.c_int, *(ctypes.c_void_p,) * 6)


@functools.cache
def moordyn_c_step():
    """MoorDyn-C's ``MoorDyn_Step`` as a ctypes function compiled code can call, or None
    where the library the Python module runs on cannot be found.

    It is the library ``cmoordyn`` is linked to (the wheel's ``moordyn.libs`` folder), so
    the systems the Python module creates are that library's.
    """
    import moordyn

    folder = os.path.join(os.path.dirname(moordyn.__file__), os.pardir, "moordyn.libs")
    found = sorted(glob.glob(os.path.join(folder, "libmoordyn*")))
    path = found[0] if found else ctypes.util.find_library("moordyn")
    if path is None:
        return None
    try:
        return _STEP_PROTOTYPE(("MoorDyn_Step", ctypes.CDLL(path)))
    except (OSError, AttributeError):
        return None


def _capsule_pointer(capsule) -> int:
    """The address of the MoorDyn system a ``cmoordyn`` capsule holds."""
    get = ctypes.pythonapi.PyCapsule_GetPointer
    get.restype, get.argtypes = ctypes.c_void_p, [ctypes.py_object, ctypes.c_char_p]
    return int(get(capsule, b"MoorDyn"))


def _as_vector(value: ArrayLike) -> Vector:
    return np.asarray(value, dtype=float).reshape(3)


@contextlib.contextmanager
def _silenced() -> Iterator[None]:
    """Send file descriptors 1 and 2 to /dev/null, flushing C and Python buffers around."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    _LIBC.fflush(None)
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        yield
    finally:
        # C stdio buffers what MoorDyn printed; flush it while fd 1 still points at /dev/null.
        _LIBC.fflush(None)
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)


class DynamicTowline:
    r"""Lumped-mass dynamic towline with seabed contact, integrated by MoorDyn v2 [1]_ [2]_.

    End A of the MoorDyn line is the plough bridle point, end B the vessel tow point; both are
    coupled (prescribed) points. See the module docstring for the model, the frame shift
    (MoorDyn z = ploughsim z - ``water_depth``), the catenary initial condition and the
    staggered coupling. All MoorDyn files live in a temporary directory removed by
    :meth:`close`; MoorDyn's console banner is discarded.

    Parameters
    ----------
    unstretched_length : float
        Unstretched length :math:`L` [m], > 0.
    diameter : float
        Volume-equivalent wire diameter :math:`d` [m] (buoyancy, drag, added mass), > 0.
    mass_per_length : float
        Mass per unit length in air :math:`m` [kg/m]; submerged weight
        :math:`w = (m - \rho\pi d^2/4)\,g` must be > 0.
    axial_stiffness : float
        Axial stiffness :math:`EA` [N], > 0.
    internal_damping : float, optional
        Internal (axial) damping :math:`BA` [N s] if >= 0; if negative, minus the damping ratio
        of each segment's axial mode (MoorDyn convention), default -0.5 (50 % of critical).
    normal_drag_coefficient, tangential_drag_coefficient : float, optional
        Morison drag coefficients normal and along the line [-] (on :math:`d` and
        :math:`\pi d`).
    normal_added_mass_coefficient, tangential_added_mass_coefficient : float, optional
        Added-mass coefficients normal and along the line [-].
    segments : int, optional
        Number of segments :math:`N` [-], >= 2.
    water_depth : float, optional
        Water depth at the plough [m], > 0: the free surface is at ploughsim z = water_depth.
    water_density : float, optional
        Sea-water density :math:`\rho` [kg/m^3].
    seabed_stiffness : float, optional
        MoorDyn ``kBot``, seabed stiffness per unit projected area [Pa/m].
    seabed_damping : float, optional
        MoorDyn ``cBot``, seabed damping per unit projected area [Pa s/m].
    seabed_friction_coefficient : float, optional
        Coulomb friction coefficient of the line on the seabed [-] (MoorDyn-C
        ``FrictionCoefficient``; MoorDyn-C has one coefficient for both directions, the
        MoorDyn-F options ``mu_kT``/``mu_kA`` do not exist there). Also used by the catenary
        initial condition.
    friction_damping : float, optional
        MoorDyn ``FricDamp`` [s/m]: the friction force is regularised as
        :math:`\min(\mu N, c_v |v| \mu N)`, so a line at rest carries no friction and creeps.
    static_friction_scale : float, optional
        MoorDyn ``StatDynFricScale`` [-], static over kinetic friction.
    internal_time_step : float, optional
        MoorDyn internal step ``dtM`` [s]. Default :func:`default_internal_step`.
    coupling_time_step : float, optional
        Intended coupling step [s], only used for the default ``internal_time_step``.
    initial_shape : {"relaxed", "catenary"}, optional
        Initial condition, see the module docstring.
    seafloor : SeafloorGrid, optional
        An uneven seabed for the line (MoorDyn's 3-D seafloor); default flat at z = 0.
    output_directory : str or Path, optional
        Where MoorDyn's own files go when they are asked for: its input file, its log
        (``writeLog 1``) and the line's node positions and tensions (``LineOutputs pt``),
        kept after :meth:`close`, with MoorDyn's console messages shown. By default
        MoorDyn is quiet and its files live in a temporary directory.
    """

    def __init__(
        self,
        unstretched_length: float,
        diameter: float,
        mass_per_length: float,
        axial_stiffness: float,
        internal_damping: float = -0.5,
        normal_drag_coefficient: float = 1.2,
        tangential_drag_coefficient: float = 0.008,
        normal_added_mass_coefficient: float = 1.0,
        tangential_added_mass_coefficient: float = 0.0,
        segments: int = 40,
        water_depth: float = 60.0,
        water_density: float = 1025.0,
        seabed_stiffness: float = 3.0e6,
        seabed_damping: float = 3.0e5,
        seabed_friction_coefficient: float = 0.0,
        friction_damping: float = 200.0,
        static_friction_scale: float = 1.0,
        internal_time_step: float | None = None,
        coupling_time_step: float = 0.01,
        initial_shape: str = "relaxed",
        output_directory: str | os.PathLike[str] | None = None,
        seafloor: SeafloorGrid | None = None,
    ) -> None:
        if initial_shape not in ("relaxed", "catenary"):
            raise ValueError(
                f"initial_shape must be 'relaxed' or 'catenary', not {initial_shape!r}"
            )
        self.initial_shape = initial_shape
        if min(unstretched_length, diameter, mass_per_length, axial_stiffness) <= 0:
            raise ValueError("need length, diameter, mass_per_length, axial_stiffness > 0")
        if int(segments) < 2 or water_depth <= 0 or seabed_friction_coefficient < 0:
            raise ValueError("need segments >= 2, water_depth > 0, friction coefficient >= 0")
        self.unstretched_length = float(unstretched_length)
        self.diameter = float(diameter)
        self.mass_per_length = float(mass_per_length)
        self.axial_stiffness = float(axial_stiffness)
        self.internal_damping = float(internal_damping)
        self.normal_drag_coefficient = float(normal_drag_coefficient)
        self.tangential_drag_coefficient = float(tangential_drag_coefficient)
        self.normal_added_mass_coefficient = float(normal_added_mass_coefficient)
        self.tangential_added_mass_coefficient = float(tangential_added_mass_coefficient)
        self.segments = int(segments)
        self.water_depth = float(water_depth)
        self.water_density = float(water_density)
        self.seabed_stiffness = float(seabed_stiffness)
        self.seabed_damping = float(seabed_damping)
        self.seabed_friction_coefficient = float(seabed_friction_coefficient)
        self.friction_damping = float(friction_damping)
        self.static_friction_scale = float(static_friction_scale)
        if self.submerged_weight_per_length <= 0:
            raise ValueError("the line must sink: mass_per_length too small for its diameter")
        if internal_time_step is None:
            internal_time_step = default_internal_step(
                self.segment_length, self.axial_stiffness, self.mass_per_length,
                coupling_time_step,
            )  # fmt: skip
        if internal_time_step <= 0:
            raise ValueError("internal_time_step must be > 0")
        self.internal_time_step = float(internal_time_step)
        self._system = None
        self._line = None
        self._directory: str | None = None
        self.output_directory = None if output_directory is None else os.fspath(output_directory)
        self.seafloor = seafloor
        self.force_on_plough = np.zeros(3)
        self.force_on_vessel = np.zeros(3)
        self.initial_force_on_plough = np.zeros(3)
        self.initial_force_on_vessel = np.zeros(3)
        self.catenary_force_on_plough = np.zeros(3)
        self.catenary_force_on_vessel = np.zeros(3)

    # ----------------------------------------------------------------- derived properties
    @property
    def segment_length(self) -> float:
        """Unstretched segment length :math:`l = L/N` [m]."""
        return self.unstretched_length / self.segments

    @property
    def submerged_weight_per_length(self) -> float:
        r"""Submerged weight per unit length :math:`w = (m - \rho\pi d^2/4)\,g` [N/m]."""
        displaced = self.water_density * math.pi * self.diameter**2 / 4.0
        return (self.mass_per_length - displaced) * GRAVITY

    def _quiet(self):
        """MoorDyn's console banner and messages discarded, unless its output was asked for."""
        return _silenced() if self.output_directory is None else contextlib.nullcontext()

    def _to_moordyn(self, position: ArrayLike) -> Vector:
        return _as_vector(position) - np.array([0.0, 0.0, self.water_depth])

    # ----------------------------------------------------------------- MoorDyn input
    def _input_file(self, bridle: Vector, vessel: Vector, seafloor_path: str | None = None) -> str:
        a, b = self._to_moordyn(bridle), self._to_moordyn(vessel)
        options = {
            "writeLog": 0 if self.output_directory is None else 1,
            "disableOutput": 1 if self.output_directory is None else 0,
            "disableOutTime": 1,
            "tScheme": "RK2",
            "dtM": self.internal_time_step,
            "g": GRAVITY,
            "rho": self.water_density,
            "WtrDpth": self.water_depth,
            "kBot": self.seabed_stiffness,
            "cBot": self.seabed_damping,
            "FrictionCoefficient": self.seabed_friction_coefficient,
            "FricDamp": self.friction_damping,
            "StatDynFricScale": self.static_friction_scale,
            "ICgenDynamic": 0,
            "threshIC": 1e-5,
            "TmaxIC": 100.0,
            "dtIC": 0.5,
        }
        if seafloor_path is not None:
            options["SeafloorFile"] = seafloor_path
        lines = [
            "--------------------- MoorDyn Input File ------------------------------------",
            "ploughsim towline (generated)",
            "----------------------- LINE TYPES ------------------------------------------",
            "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
            "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)",
            f"wire {self.diameter!r} {self.mass_per_length!r} {self.axial_stiffness!r} "
            f"{self.internal_damping!r} 0.0 {self.normal_drag_coefficient!r} "
            f"{self.normal_added_mass_coefficient!r} {self.tangential_drag_coefficient!r} "
            f"{self.tangential_added_mass_coefficient!r}",
            "---------------------- POINTS --------------------------------",
            "ID Attachment X Y Z M V CdA CA",
            "(-) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)",
            f"1 Coupled {a[0]!r} {a[1]!r} {a[2]!r} 0 0 0 0",
            f"2 Coupled {b[0]!r} {b[1]!r} {b[2]!r} 0 0 0 0",
            "---------------------- LINES --------------------------------------",
            "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs",
            "(-) (-) (-) (-) (m) (-) (-)",
            f"1 wire 1 2 {self.unstretched_length!r} {self.segments} "
            + ("-" if self.output_directory is None else "pt"),
            "---------------------- OPTIONS -----------------------------------------",
            *(f"{value} {key}" for key, value in options.items()),
            "------------------------- need this line -------------------------------------",
        ]
        return "\n".join(lines) + "\n"

    # ----------------------------------------------------------------- initial condition
    def catenary_nodes(self, vessel_position: ArrayLike, bridle_position: ArrayLike) -> Vector:
        """Quasi-static MoorPy catenary node positions, shape (N+1, 3) [m], ploughsim frame.

        Also sets :attr:`catenary_force_on_plough` and :attr:`catenary_force_on_vessel` [N]
        from the catenary end forces. Needs the vessel end at or above the bridle. A bridle
        above the seabed (z > 0) is handled as a line that cannot touch a seabed that far
        below it; a bridle on the seabed lets the line rest on it, with friction.
        """
        bridle, vessel = _as_vector(bridle_position), _as_vector(vessel_position)
        chord = vessel - bridle
        horizontal = float(np.hypot(chord[0], chord[1]))
        if not (chord[2] >= 0.0 and horizontal > 0.0):
            raise ValueError("need the vessel end above the bridle and horizontally apart")
        # MoorPy's CB < 0 is the (negative) height of end A above the seabed: no contact there.
        seabed = -float(bridle[2]) if bridle[2] > 1e-6 else self.seabed_friction_coefficient
        from moorpy.Catenary import catenary  # on first use: a run without a line needs none

        fax, faz, fbx, fbz, info = catenary(
            horizontal, float(chord[2]), self.unstretched_length, self.axial_stiffness,
            self.submerged_weight_per_length, CB=seabed, nNodes=self.segments + 1, plots=1,
        )  # fmt: skip
        direction = np.array([chord[0] / horizontal, chord[1] / horizontal, 0.0])
        x, z = np.asarray(info["X"], dtype=float), np.asarray(info["Z"], dtype=float)
        nodes = bridle + np.outer(x, direction) + np.outer(z, [0.0, 0.0, 1.0])
        nodes[0], nodes[-1] = bridle, vessel
        up = np.array([0.0, 0.0, 1.0])
        self.catenary_force_on_plough = fax * direction + faz * up
        self.catenary_force_on_vessel = fbx * direction + fbz * up
        return nodes

    def initialise(self, vessel_position: ArrayLike, bridle_position: ArrayLike) -> Vector:
        """Create the MoorDyn system at rest (see ``initial_shape``); return the plough force.

        The returned force [N, world frame] is the line's initial force on the plough, to
        apply during the first engine step (staggered coupling); it and the vessel-end force
        are kept in :attr:`initial_force_on_plough`, :attr:`initial_force_on_vessel` (and
        :attr:`force_on_plough`, :attr:`force_on_vessel`). With ``initial_shape="catenary"``
        these are the MoorPy catenary forces. Positions [m] in the ploughsim frame. Any
        previous MoorDyn system of this object is closed first.
        """
        import moordyn

        self.close()
        bridle, vessel = _as_vector(bridle_position), _as_vector(vessel_position)
        nodes = self.catenary_nodes(vessel, bridle)
        if self.output_directory is None:
            self._directory = tempfile.mkdtemp(prefix="ploughsim_moordyn_")
        else:
            os.makedirs(self.output_directory, exist_ok=True)
            self._directory = self.output_directory
        path = os.path.join(self._directory, "towline.dat")
        seafloor_path = None
        if self.seafloor is not None:
            # MoorDyn reads the option's path as given, relative to the working directory,
            # and splits its input lines at spaces
            seafloor_path = os.path.abspath(os.path.join(self._directory, "seafloor.txt"))
            if any(character.isspace() for character in seafloor_path):
                raise ValueError(f"MoorDyn cannot read a path with spaces: {seafloor_path!r}")
            with open(seafloor_path, "w", encoding="ascii") as handle:
                handle.write(self.seafloor.file_text(self.water_depth))
        with open(path, "w", encoding="ascii") as handle:
            handle.write(self._input_file(bridle, vessel, seafloor_path))
        x = [*self._to_moordyn(bridle), *self._to_moordyn(vessel)]
        with self._quiet():
            self._system = moordyn.Create(path)
            if self.initial_shape == "relaxed":
                status = moordyn.Init(self._system, x, [0.0] * 6)
            else:
                status = moordyn.Init_NoIC(self._system, x, [0.0] * 6)
            if status != 0:
                raise RuntimeError(f"MoorDyn initialisation failed with code {status}")
            self._line = moordyn.GetLine(self._system, 1)
            if self.initial_shape == "catenary":
                state = os.path.join(self._directory, "state.bin")
                moordyn.SaveState(self._system, state)
                self._write_line_state(state, nodes)
                moordyn.LoadState(self._system, state)
        if self.initial_shape == "relaxed":
            points = (moordyn.GetPoint(self._system, i) for i in (1, 2))
            forces = [np.asarray(moordyn.GetPointForce(point), dtype=float) for point in points]
            self.initial_force_on_plough, self.initial_force_on_vessel = forces
        else:
            self.initial_force_on_plough = self.catenary_force_on_plough.copy()
            self.initial_force_on_vessel = self.catenary_force_on_vessel.copy()
        self.force_on_plough = self.initial_force_on_plough.copy()
        self.force_on_vessel = self.initial_force_on_vessel.copy()
        return self.force_on_plough.copy()

    def _write_line_state(self, path: str, nodes: Vector) -> None:
        """Put the interior nodes at ``nodes`` (ploughsim frame), at rest, in a state file."""
        # Layout (MoorDyn 2.x, as moordyn.moorpyic writes it): b"MoorDyn", 2 version bytes,
        # uint64 size, uint64 instance count, then per instance uint64 rows, uint64 columns
        # and rows x columns doubles. The line is the last instance, rows = N - 1 interior
        # nodes, columns = position and velocity.
        with open(path, "rb") as handle:
            data = bytearray(handle.read())
        offset = 9 + 16
        (count,) = struct.unpack_from("<Q", data, 17)
        last = None
        for _ in range(count):
            rows, columns = struct.unpack_from("<QQ", data, offset)
            last = (offset + 16, rows, columns)
            offset += 16 + 8 * rows * columns
        if data[:7] != b"MoorDyn" or last is None or offset != len(data):
            raise RuntimeError("unexpected MoorDyn state file layout")
        start, rows, columns = last
        if (rows, columns) != (self.segments - 1, 6):
            raise RuntimeError(f"unexpected MoorDyn line state shape {(rows, columns)}")
        state = np.zeros((rows, columns))
        state[:, :3] = [self._to_moordyn(node) for node in nodes[1:-1]]
        data[start : start + 8 * rows * columns] = state.astype("<f8").tobytes()
        with open(path, "wb") as handle:
            handle.write(bytes(data))

    # ----------------------------------------------------------------- time stepping
    def step(
        self,
        time: float,
        time_step: float,
        vessel_position: ArrayLike,
        vessel_velocity: ArrayLike,
        bridle_position: ArrayLike,
        bridle_velocity: ArrayLike,
    ) -> Vector:
        """Advance MoorDyn from ``time`` over ``time_step`` [s]; return the force on the plough.

        Positions [m] (ploughsim frame) and velocities [m/s] are those of the ends at
        ``time``; MoorDyn moves the ends along these velocities during the step. The returned
        world force on the plough at the bridle [N] is the line force at ``time + time_step``,
        to apply during the next engine step; :attr:`force_on_vessel` holds the vessel end's.
        """
        import moordyn

        if self._system is None:
            raise RuntimeError("call initialise() first")
        x = [*self._to_moordyn(bridle_position), *self._to_moordyn(vessel_position)]
        v = [*_as_vector(bridle_velocity), *_as_vector(vessel_velocity)]
        forces = np.asarray(
            moordyn.Step(self._system, x, v, float(time), float(time_step)), dtype=float
        )
        self.force_on_plough, self.force_on_vessel = forces[:3].copy(), forces[3:6].copy()
        return self.force_on_plough.copy()

    def system_address(self) -> int:
        """The address of the MoorDyn system, for compiled code that calls
        :func:`moordyn_c_step` on it (the frame shift is the caller's: MoorDyn z =
        ploughsim z - :attr:`water_depth`)."""
        if self._system is None:
            raise RuntimeError("call initialise() first")
        return _capsule_pointer(self._system)

    def set_end_forces(self, force_on_plough: ArrayLike, force_on_vessel: ArrayLike) -> None:
        """The end forces [N] of a step taken on the system by compiled code."""
        self.force_on_plough = _as_vector(force_on_plough).copy()
        self.force_on_vessel = _as_vector(force_on_vessel).copy()

    def set_unstretched_length(self, length: float, rate: float = 0.0) -> None:
        """Pay out or haul in: set the unstretched length [m] and its rate [m/s] (winch).

        MoorDyn keeps the number of segments and stretches each one; the internal step
        must have been chosen for the shortest length the line will reach (Courant limit).
        """
        import moordyn

        if self._line is None:
            raise RuntimeError("call initialise() first")
        if not length > 0.0:
            raise ValueError(f"length must be > 0, got {length!r}")
        moordyn.SetLineUnstretchedLength(self._line, float(length))
        moordyn.SetLineUnstretchedLengthVel(self._line, float(rate))
        self.unstretched_length = float(length)

    # ----------------------------------------------------------------- outputs
    def node_positions(self) -> Vector:
        """Node positions, shape (N+1, 3) [m], ploughsim frame, node 0 at the plough."""
        import moordyn

        if self._line is None:
            raise RuntimeError("call initialise() first")
        nodes = np.array([moordyn.GetLineNodePos(self._line, i) for i in range(self.segments + 1)])
        nodes[:, 2] += self.water_depth
        return nodes

    @property
    def tension_at_plough(self) -> float:
        """Magnitude of the line force on the plough [N] (includes the end node's load)."""
        return float(np.linalg.norm(self.force_on_plough))

    @property
    def tension_at_vessel(self) -> float:
        """Magnitude of the line force on the vessel [N] (includes the end node's load)."""
        return float(np.linalg.norm(self.force_on_vessel))

    @staticmethod
    def _elevation(segment: Vector) -> float:
        return float(np.arctan2(segment[2], np.hypot(segment[0], segment[1])))

    @property
    def angle_at_plough(self) -> float:
        """Elevation of the first segment, plough toward vessel [rad above horizontal]."""
        nodes = self.node_positions()
        return self._elevation(nodes[1] - nodes[0])

    @property
    def angle_at_vessel(self) -> float:
        """Elevation of the last segment, toward the vessel [rad above horizontal]."""
        nodes = self.node_positions()
        return self._elevation(nodes[-1] - nodes[-2])

    @property
    def layback(self) -> float:
        """Horizontal distance from the plough end to the vessel end [m]."""
        nodes = self.node_positions()
        return float(np.hypot(*(nodes[-1] - nodes[0])[:2]))

    def touchdown_distance(
        self, tolerance: float | None = None, nodes: Vector | None = None
    ) -> float:
        """Horizontal distance from the plough end to the touchdown node [m].

        The touchdown node is the last of the run of nodes from the plough that lie on the
        seabed (within ``tolerance`` [m] of it, default the wire diameter; the seafloor grid's
        height where there is one); 0 if the plough end itself is off the seabed.
        """
        tolerance = self.diameter if tolerance is None else float(tolerance)
        nodes = self.node_positions() if nodes is None else nodes  # passed: read once
        bed = np.zeros(len(nodes)) if self.seafloor is None else self.seafloor.heights_at(nodes)
        grounded = nodes[:, 2] - bed <= tolerance
        if not grounded[0]:
            return 0.0
        last = len(nodes) - 1 if grounded.all() else int(np.argmin(grounded)) - 1
        return float(np.hypot(*(nodes[last] - nodes[0])[:2]))

    # ----------------------------------------------------------------- lifetime
    def close(self) -> None:
        """Free the MoorDyn system and remove its temporary directory; safe to repeat."""
        if self._system is not None:
            import moordyn

            with self._quiet():
                moordyn.Close(self._system)
            self._system = None
            self._line = None
        if self._directory is not None:
            if self.output_directory is None:  # asked-for output is kept
                shutil.rmtree(self._directory, ignore_errors=True)
            self._directory = None

    def __enter__(self) -> DynamicTowline:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()
