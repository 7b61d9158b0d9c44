"""Route geometry: the polyline in survey coordinates with its KP, and stations along it.

A route is read from a CSV of ``kp, easting, northing`` [m] (a header row; KP strictly
increasing) or from a GeoJSON ``LineString`` (a bare geometry, a Feature or the first
Feature of a FeatureCollection), whose KP is the start KP plus the length along it.
Between vertices the position is linear in KP, so a CSV's KP (the surveyed chainage)
is honoured even where it differs from the polyline length by the survey's rounding.

A CSV may separate its columns by commas or semicolons and may give a length unit in
the header (``kp [km]``, ``easting (m)``); its cells are plain numbers. Text is UTF-8
(with or without a byte-order mark) or UTF-16 with a byte-order mark; anything else is
refused naming the encoding to save it in.
"""

from __future__ import annotations

import csv
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ploughsim.deck.errors import DeckError

GEOMETRY_KEY = "route.geometry"

#: Most stations a route may have: 10 000 km at 10 m (the arrays along KP stay some
#: hundreds of MB; a KP typed in millimetres or a spacing far too fine is stopped here).
MAXIMUM_STATIONS = 1_000_000


@dataclass(frozen=True)
class RouteLine:
    """A route: KP [m] of each vertex, strictly increasing, and its easting, northing [m]."""

    kp: np.ndarray
    easting: np.ndarray
    northing: np.ndarray

    @property
    def length(self) -> float:
        """KP span of the route [m]."""
        return float(self.kp[-1] - self.kp[0])

    def position(self, kp) -> tuple[np.ndarray, np.ndarray]:
        """Easting and northing at the KPs ``kp`` [m] (linear between vertices)."""
        return np.interp(kp, self.kp, self.easting), np.interp(kp, self.kp, self.northing)

    def tangent(self, kp) -> tuple[np.ndarray, np.ndarray]:
        """Unit direction (east, north) of the segment each KP lies on."""
        segment = np.clip(np.searchsorted(self.kp, kp, side="right") - 1, 0, self.kp.size - 2)
        east = np.diff(self.easting)[segment]
        north = np.diff(self.northing)[segment]
        norm = np.hypot(east, north)
        return east / norm, north / norm

    def project(self, easting: float, northing: float) -> tuple[float, float]:
        """The KP of the route point nearest (easting, northing), and the distance to it [m]."""
        start = np.column_stack([self.easting[:-1], self.northing[:-1]])
        span = np.column_stack([np.diff(self.easting), np.diff(self.northing)])
        point = np.array([easting, northing])
        fraction = np.clip(
            np.einsum("ij,ij->i", point - start, span) / np.einsum("ij,ij->i", span, span),
            0.0,
            1.0,
        )
        nearest = start + fraction[:, None] * span
        distance = np.hypot(*(nearest - point).T)
        best = int(np.argmin(distance))
        kp = self.kp[best] + fraction[best] * (self.kp[best + 1] - self.kp[best])
        return float(kp), float(distance[best])


def _refuse(message: str) -> DeckError:
    return DeckError([(GEOMETRY_KEY, message)])


def _checked(kp, easting, northing, path: Path) -> RouteLine:
    kp, easting, northing = (np.asarray(values, dtype=float) for values in (kp, easting, northing))
    if kp.size < 2:
        raise _refuse(f"{path.name}: a route needs at least two points, got {kp.size}")
    if not np.all(np.isfinite(np.concatenate([kp, easting, northing]))):
        raise _refuse(f"{path.name}: every KP, easting and northing must be a finite number")
    steps = np.diff(kp)
    if np.any(steps <= 0.0):
        row = int(np.flatnonzero(steps <= 0.0)[0]) + 1
        raise _refuse(
            f"{path.name}: KP must increase strictly along the route; point {row} has KP "
            f"{kp[row]:g} m after {kp[row - 1]:g} m"
        )
    if np.any(np.hypot(np.diff(easting), np.diff(northing)) <= 0.0):
        raise _refuse(f"{path.name}: two consecutive points are at the same position")
    return RouteLine(kp, easting, northing)


def _header_column(cell: str, path: Path) -> tuple[str, float]:
    """A header cell's name (lower case) and the factor of its unit to metres: ``kp``,
    ``kp [km]``, ``easting (m)``."""
    match = re.fullmatch(r"\s*([^\[\(]*?)\s*(?:[\[\(]\s*([^\]\)]*?)\s*[\]\)])?\s*", cell)
    name, unit = (match.group(1), match.group(2)) if match else (cell.strip(), None)
    name = name.lower()
    if not unit or name not in ("kp", "easting", "northing"):
        return name, 1.0
    from ploughsim.units import to_si

    try:
        return name, to_si(f"1 {unit}", "length")
    except (ValueError, TypeError) as error:
        raise _refuse(f"{path.name}: column {cell.strip()!r}: {error}") from None


def _decoded(path: Path) -> str:
    """The file's text: UTF-8 (a BOM allowed) or UTF-16 with its BOM."""
    data = path.read_bytes()
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        return data.decode("utf-16")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise _refuse(
            f"{path.name}: not UTF-8 text (byte 0x{data[error.start]:02x} at position "
            f"{error.start}); save it as UTF-8 (or UTF-16 with a byte-order mark)"
        ) from None


def _read_csv(path: Path) -> RouteLine:
    lines = [line for line in _decoded(path).splitlines() if line.strip()]
    lines = [line for line in lines if not line.lstrip().startswith("#")]
    delimiter = ";" if lines and ";" in lines[0] and "," not in lines[0] else ","
    rows = list(csv.reader(lines, delimiter=delimiter))
    header = [_header_column(cell, path) for cell in rows[0]] if rows else []
    names = [name for name, _ in header]
    missing = [name for name in ("kp", "easting", "northing") if name not in names]
    if missing:
        raise _refuse(
            f"{path.name}: needs a header row with columns kp, easting, northing (in m, or "
            f"a unit in brackets: kp [km]); missing {missing}"
        )
    columns = [names.index(name) for name in ("kp", "easting", "northing")]
    factors = np.array([header[c][1] for c in columns])
    values = []
    for number, row in enumerate(rows[1:], start=2):
        try:
            values.append([float(row[c]) for c in columns])
        except IndexError:
            raise _refuse(f"{path.name}: row {number} has {len(row)} columns") from None
        except ValueError:
            cells = ", ".join(repr(row[c].strip()) for c in columns)
            raise _refuse(
                f"{path.name}: row {number} ({cells}): kp, easting and northing must be plain "
                f"numbers (a unit goes in the header, kp [km])"
            ) from None
    return _checked(*(np.array(values).reshape(-1, 3) * factors).T, path)


def _line_coordinates(document, path: Path) -> list:
    if isinstance(document, dict) and document.get("type") == "FeatureCollection":
        features = document.get("features") or []
        if not isinstance(features, list) or not features:
            raise _refuse(f"{path.name}: the FeatureCollection has no features")
        document = features[0]
    if isinstance(document, dict) and document.get("type") == "Feature":
        document = document.get("geometry") or {}
    kind = document.get("type") if isinstance(document, dict) else type(document).__name__
    if kind != "LineString":
        raise _refuse(
            f"{path.name}: expected a GeoJSON LineString (a geometry, a Feature or a "
            f"FeatureCollection whose first feature is one), got {kind!r}"
        )
    coordinates = document.get("coordinates")
    if not isinstance(coordinates, list):
        raise _refuse(f"{path.name}: the LineString's coordinates must be a list of points")
    return coordinates


def _read_geojson(path: Path, start_kp: float) -> RouteLine:
    try:
        document = json.loads(_decoded(path))
    except json.JSONDecodeError as error:
        raise _refuse(f"{path.name}: not JSON ({error.msg}, line {error.lineno})") from None
    coordinates = _line_coordinates(document, path)
    try:
        points = np.array([[float(c[0]), float(c[1])] for c in coordinates]).reshape(-1, 2)
    except (TypeError, ValueError, IndexError, KeyError):
        raise _refuse(
            f"{path.name}: each coordinate must be [easting, northing] in numbers (m)"
        ) from None
    if points.shape[0] < 2:
        raise _refuse(f"{path.name}: a route needs at least two points, got {points.shape[0]}")
    if not np.all(np.isfinite(points)):
        raise _refuse(f"{path.name}: every easting and northing must be a finite number")
    lengths = np.hypot(*np.diff(points, axis=0).T)
    kp = start_kp + np.concatenate([[0.0], np.cumsum(lengths)])
    return _checked(kp, points[:, 0], points[:, 1], path)


def read_route(file: str, folder: Path, start_kp: float = 0.0) -> RouteLine:
    """Read the route file named by ``route.geometry``, relative to the deck's folder.

    Raises
    ------
    DeckError
        Naming ``route.geometry``: a missing or unreadable file, a wrong format, fewer
        than two points, or a KP that does not increase strictly.
    """
    path = Path(file) if Path(file).is_absolute() else folder / file
    if not path.is_file():
        raise _refuse(f"no such file: {path}")
    try:
        if path.suffix.lower() in (".geojson", ".json"):
            return _read_geojson(path, start_kp)
        return _read_csv(path)
    except (OSError, UnicodeDecodeError) as error:
        raise _refuse(f"cannot read {path}: {error}") from None


def _check_station_count(route: RouteLine, spacing: float) -> None:
    count = route.length / spacing + 1.0
    if not count <= MAXIMUM_STATIONS:
        raise DeckError(
            [
                (
                    "route.station_spacing",
                    f"{spacing:g} m along a route of {route.length:.6g} m (KP {route.kp[0]:g} "
                    f"to {route.kp[-1]:.6g} m in {GEOMETRY_KEY}) gives {count:.3g} stations; "
                    f"at most {MAXIMUM_STATIONS}: a longer spacing, or check the route's KP "
                    f"are in metres",
                )
            ]
        )


def station_kps(route: RouteLine, spacing: float) -> np.ndarray:
    """Station KPs every ``spacing`` from the route's start, and its end [m].

    Raises
    ------
    DeckError
        Naming ``route.station_spacing`` beyond :data:`MAXIMUM_STATIONS` stations.
    """
    _check_station_count(route, spacing)
    count = int(np.floor(route.length / spacing + 1e-9))
    stations = route.kp[0] + spacing * np.arange(count + 1)
    if route.kp[-1] - stations[-1] > 1e-6 * spacing:
        stations = np.append(stations, route.kp[-1])
    return stations
