"""Route geometry: the polyline in survey coordinates with its KP, and stations along it.

A route is read from a CSV of ``kp, easting, northing`` [m] (a header row; KP strictly
increasing) or from a GeoJSON ``LineString`` (a bare geometry, a Feature or the first
Feature of a FeatureCollection), whose KP is the start KP plus the length along it.
Between vertices the position is linear in KP, so a CSV's KP (the surveyed chainage)
is honoured even where it differs from the polyline length by the survey's rounding.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ploughsim.deck.errors import DeckError

GEOMETRY_KEY = "route.geometry"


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


def _read_csv(path: Path) -> RouteLine:
    rows = [row for row in csv.reader(path.read_text(encoding="utf-8-sig").splitlines()) if row]
    rows = [row for row in rows if not row[0].lstrip().startswith("#")]
    header = [name.strip().lower() for name in rows[0]] if rows else []
    missing = [name for name in ("kp", "easting", "northing") if name not in header]
    if missing:
        raise _refuse(f"{path.name}: needs columns kp, easting, northing; missing {missing}")
    columns = [header.index(name) for name in ("kp", "easting", "northing")]
    try:
        values = np.array([[float(row[c]) for c in columns] for row in rows[1:]])
    except (ValueError, IndexError):
        raise _refuse(f"{path.name}: every row needs numbers in kp, easting, northing") from None
    return _checked(*values.reshape(-1, 3).T, path)


def _line_coordinates(document: dict, path: Path) -> list:
    if document.get("type") == "FeatureCollection":
        features = document.get("features") or []
        if not features:
            raise _refuse(f"{path.name}: the FeatureCollection has no features")
        document = features[0]
    if document.get("type") == "Feature":
        document = document.get("geometry") or {}
    if document.get("type") != "LineString":
        raise _refuse(f"{path.name}: expected a GeoJSON LineString, got {document.get('type')!r}")
    return document.get("coordinates") or []


def _read_geojson(path: Path, start_kp: float) -> RouteLine:
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise _refuse(f"{path.name}: not JSON ({error.msg}, line {error.lineno})") from None
    try:
        points = np.array([[float(c[0]), float(c[1])] for c in _line_coordinates(document, path)])
    except (TypeError, ValueError, IndexError):
        raise _refuse(f"{path.name}: each coordinate must be [easting, northing]") from None
    if points.shape[0] < 2:
        raise _refuse(f"{path.name}: a route needs at least two points")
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


def station_kps(route: RouteLine, spacing: float) -> np.ndarray:
    """Station KPs every ``spacing`` from the route's start, and its end [m]."""
    count = int(np.floor(route.length / spacing + 1e-9))
    stations = route.kp[0] + spacing * np.arange(count + 1)
    if route.kp[-1] - stations[-1] > 1e-6 * spacing:
        stations = np.append(stations, route.kp[-1])
    return stations
