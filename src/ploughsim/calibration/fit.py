r"""The lumped tow-force balance, its least-squares fit to a tow log, and the result.

A tow log is a table of steady tow records (share depth, speed, tow force). The model
fitted to it is the lumped steady force balance of docs/references.md#force-balance with a
horizontal towline (:math:`\psi = 0`):

.. math:: T = F_h(D, V; \theta) + \mu\,\big(W' + F_v(D, V; \theta)\big)

* :math:`T` [N]: measured horizontal tow force at the plough.
* :math:`F_h = F_{static} + F_{rate}` [N]: forward share resistance of the deck's soil
  model (:mod:`ploughsim.model.soil`) with trial coefficients :math:`\theta`.
* :math:`F_v` [N]: the soil model's vertical share force, downward positive
  (``vertical_force_ratio`` times :math:`F_h`).
* :math:`W'` [N]: submerged weight of the whole plough (body, steering frame, both skid
  arms), :math:`W' = m\,g\,(1 - \rho_w/\rho_{eff})` offshore and :math:`m g` onshore, taken
  from :attr:`ploughsim.model.geometry.MechanismGeometry.total_submerged_weight`, the
  number the multibody and steady models use.
* :math:`\mu` [-]: one effective friction coefficient for the skids and the heel; the
  calibrated deck gets it as both ``plough.skids.friction_coefficient`` and
  ``plough.heel.friction_coefficient``.

With equal skid and heel friction the balance does not depend on how the normal load is
shared between skids and heel, so it holds exactly for the full model's steady state with
a horizontal towline, up to the friction and share regularisation (0.2 % at 300 m/h;
``tests/test_calibration.py`` checks it against :func:`ploughsim.steady.steady_state`).

Fitted parameters :math:`\theta` by soil model (names as in the deck):

``sand_cathie_wintgens``
    ``friction`` (:math:`\mu`), ``static_coefficient`` (:math:`G_s`), ``rate_coefficient``
    (:math:`G_d`); the cavitation coefficient, permeability and unit weights stay as in the
    deck. Onshore (``seabed.water_depth = 0``) the rate term is zero, so :math:`G_d` is not
    identifiable and is dropped from the fit (the result says so in ``notes``).
``clay_undrained``
    ``friction``, ``clay_coefficient`` (:math:`G_c`), ``rate_factor_per_log_cycle``
    (:math:`\lambda`).

Any other model needs an explicit list of the soil-section keys to fit (``fit=``); it is
then fitted through :func:`ploughsim.build.soil.soil_model_from_deck` like the two above.

Assumptions
-----------
* Steady towing: every log row is an average over a stretch of constant depth and speed,
  so there is no inertia, and the plough stays on its skids and heel
  (:math:`W' + F_v > 0`).
* The tow force is the horizontal force at the plough (the bridle load cell, or the
  vessel tension corrected for the towline): a towline inclined at :math:`\psi` would need
  :math:`T(\cos\psi + \mu\sin\psi)` on the left.
* Lumped friction: one :math:`\mu` stands for the skids, the heel and the share sides.
* Errors: independent, equal-variance Gaussian errors in the tow force; depth and speed
  exact. The standard errors and confidence intervals are the linearised (Jacobian) ones.

References
----------
* docs/references.md: #force-balance, #sand-tow-force and #clay-tow-force.
* Cathie, D. N. and Wintgens, J.-F. (2001) Pipeline trenching using plows: performance and
  geotechnical hazards. OTC 13143.
* Bates, D. M. and Watts, D. G. (1988) *Nonlinear Regression Analysis and Its
  Applications*, Wiley, ch. 2 (linearised inference for nonlinear least squares).
* Belsley, D. A., Kuh, E. and Welsch, R. E. (1980) *Regression Diagnostics*, Wiley, ch. 3
  (condition number of the column-scaled design matrix).
"""

from __future__ import annotations

import datetime
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError
from scipy import optimize, stats

from ploughsim.build.geometry import build_mechanism_geometry
from ploughsim.build.soil import soil_model_from_deck
from ploughsim.build.soil_laws import SOIL_LAWS
from ploughsim.calibration.tow_log import TowLog, TowLogError
from ploughsim.deck.loader import Scenario
from ploughsim.deck.quantities import AngleRange
from ploughsim.version import __version__

#: Name of the effective skid/heel friction coefficient among the fitted parameters.
FRICTION = "friction"
#: Bounds of the effective friction coefficient [-] (the deck's friction range).
FRICTION_BOUNDS = (0.0, 2.0)
#: Parameters fitted by default, per soil model (deck keys of the ``[soil]`` section).
DEFAULT_PARAMETERS: dict[str, tuple[str, ...]] = {
    name: (FRICTION, *law.calibration_parameters) for name, law in SOIL_LAWS.items()
}
#: Default parameters of the wedge model in clay (no friction angle, no rate term).
_WEDGE_CLAY_PARAMETERS = (FRICTION, "undrained_shear_strength")
#: Soil models calibrated without an explicit parameter list.
SUPPORTED_MODELS = tuple(DEFAULT_PARAMETERS)
#: Per model, the parameter that only a range of depths separates from the friction term,
#: and the one that only a range of speeds identifies.
_DEPTH_PARAMETER = {name: law.depth_parameter for name, law in SOIL_LAWS.items()}
_SPEED_PARAMETER = {name: law.speed_parameter for name, law in SOIL_LAWS.items()}
#: Sand parameters that act only through the pore-pressure rate term, zero onshore.
_SAND_RATE_ONLY = ("rate_coefficient", "cavitation_coefficient", "permeability")
#: Symbols of the equations, accepted as aliases in ``fit`` and ``fixed``.
SYMBOLS = {
    FRICTION: "mu",
    "static_coefficient": "G_s",
    "rate_coefficient": "G_d",
    "cavitation_coefficient": "G_cav",
    "clay_coefficient": "G_c",
    "rate_factor_per_log_cycle": "lambda",
    "friction_angle": "phi",
    "undrained_shear_strength": "s_u",
}
_ALIASES = {symbol.lower(): name for name, symbol in SYMBOLS.items()}
#: A warning is given above this condition number of the column-scaled JᵀJ.
CONDITION_WARNING_THRESHOLD = 1e10
#: Finite-difference step of the statistics Jacobian, relative to the parameter.
_RELATIVE_STEP = float(np.finfo(float).eps ** (1.0 / 3.0))
#: Confidence level of the reported intervals.
CONFIDENCE_LEVEL = 0.95


class CalibrationError(ValueError):
    """A calibration cannot be set up (unsupported model, unknown or conflicting parameter)."""


# ---------------------------------------------------------------------------------------
# The lumped model


def submerged_weight(scenario: Scenario) -> float:
    r"""Submerged weight of the whole plough, :math:`W'` [N].

    :math:`W' = m\,g\,(1 - \rho_w/\rho_{eff})` with :math:`m` the total mass (body,
    steering frame, two skid arms) offshore, :math:`m g` onshore (``water_depth = 0``);
    the same number the multibody and steady models use
    (:attr:`~ploughsim.model.geometry.MechanismGeometry.total_submerged_weight`).
    """
    return float(build_mechanism_geometry(scenario.deck).total_submerged_weight)


def _canonical(name: str) -> str:
    return _ALIASES.get(name.strip().lower(), name.strip())


def _soil_parameters(soil: Any) -> dict[str, tuple[float, float]]:
    """Numeric keys of a soil section with their bounds [lower, upper] from the schema.

    A key with no lower bound in the schema gets 0: the models' coefficients are
    non-negative. (A strict bound, ``gt``, is taken as inclusive; the optimiser stays
    inside the bounds, and a fixed value is checked by the schema itself.)
    """
    bounds = {}
    for name, info in type(soil).model_fields.items():
        if info.annotation is not float:
            continue
        lower, upper = None, math.inf
        for constraint in info.metadata:
            for attribute in ("ge", "gt"):
                if getattr(constraint, attribute, None) is not None:
                    bound = float(getattr(constraint, attribute))
                    lower = bound if lower is None else max(lower, bound)
            for attribute in ("le", "lt"):
                if getattr(constraint, attribute, None) is not None:
                    upper = min(upper, float(getattr(constraint, attribute)))
            if isinstance(constraint, AngleRange):
                lower = constraint.minimum if lower is None else max(lower, constraint.minimum)
                upper = min(upper, constraint.maximum)
        bounds[name] = (0.0 if lower is None else lower, upper)
    return bounds


def _deck_friction(scenario: Scenario) -> float | None:
    """The deck's skid friction if the heel has the same, else None (no single mu)."""
    plough = scenario.deck.plough
    if plough.skids.friction_coefficient == plough.heel.friction_coefficient:
        return float(plough.skids.friction_coefficient)
    return None


class _LumpedModel:
    """T(D, V) of the lumped balance for one deck, with parameters set by name."""

    def __init__(self, scenario: Scenario):
        self.soil_section = scenario.deck.soil
        self.water_depth = scenario.deck.seabed.water_depth
        self.share = scenario.deck.plough.share
        self.base_directory = None if scenario.source is None else scenario.source.parent
        self.submerged_weight = submerged_weight(scenario)

    def __call__(
        self, values: Mapping[str, float], depth: np.ndarray, speed: np.ndarray
    ) -> np.ndarray:
        soil_values = {name: float(v) for name, v in values.items() if name != FRICTION}
        # model_copy skips validation: the fit keeps trial values within the schema bounds,
        # and validating at every residual evaluation would cost more than the model.
        section = self.soil_section.model_copy(update=soil_values)
        try:
            soil = soil_model_from_deck(section, self.water_depth, self.share, self.base_directory)
        except Exception as error:  # a model this module does not know how to build
            raise CalibrationError(
                f"cannot build soil model {getattr(section, 'model', '?')!r} for the fit "
                f"({type(error).__name__}: {error}); supported: {', '.join(SUPPORTED_MODELS)}"
            ) from error
        friction = float(values[FRICTION])
        forces = np.empty(len(depth))
        for index, (share_depth, forward_speed) in enumerate(zip(depth, speed, strict=True)):
            resistance = soil.resistance(float(share_depth), float(forward_speed))
            forces[index] = resistance.forward + friction * (
                self.submerged_weight + resistance.vertical
            )
        return forces


def lumped_tow_force(
    scenario: Scenario,
    depth: Iterable[float] | float,
    speed: Iterable[float] | float,
    parameters: Mapping[str, float] | None = None,
) -> np.ndarray:
    r"""Steady horizontal tow force of the lumped balance [N].

    .. math:: T = F_h(D, V) + \mu\,\big(W' + F_v(D, V)\big)

    Parameters
    ----------
    scenario
        The deck: soil model and its coefficients, plough weight, water depth.
    depth, speed
        Share depth [m] and forward speed [m/s], broadcast against each other.
    parameters
        Values replacing the deck's: ``friction`` (:math:`\mu`) and soil keys (symbols
        such as ``G_s`` are accepted). ``friction`` defaults to the deck's skid and heel
        coefficient, which must then be equal.

    Returns
    -------
    numpy.ndarray
        T [N], shape of the broadcast inputs.
    """
    depth_array, speed_array = np.broadcast_arrays(
        np.asarray(depth, dtype=float), np.asarray(speed, dtype=float)
    )
    values = {_canonical(name): float(value) for name, value in (parameters or {}).items()}
    if FRICTION not in values:
        friction = _deck_friction(scenario)
        if friction is None:
            raise CalibrationError(
                "the deck's skid and heel friction coefficients differ: give 'friction'"
            )
        values[FRICTION] = friction
    model = _LumpedModel(scenario)
    forces = model(values, depth_array.reshape(-1), speed_array.reshape(-1))
    return forces.reshape(depth_array.shape)


# ---------------------------------------------------------------------------------------
# The result


@dataclass(frozen=True, eq=False)
class CalibrationResult:
    """Fitted coefficients with their uncertainty and the quality of the fit.

    Attributes
    ----------
    model
        Soil model name (``soil.model`` of the deck).
    parameter_names
        Fitted parameters, in the order of the covariance rows.
    values
        Fitted values [-] (``friction`` is :math:`\\mu`, the others are ``[soil]`` keys).
    standard_errors
        Linearised standard errors, square roots of the covariance diagonal [-];
        ``inf`` when the parameter is not determined.
    confidence_intervals
        95 % intervals, value :math:`\\pm t_{0.975, n-p}` standard error [-].
    covariance
        :math:`s^2 (J^T J)^{-1}`, with :math:`s^2 = RSS/(n-p)` and J the Jacobian of the
        residuals [N] at the optimum, (p, p).
    correlation
        Correlation matrix of the estimates, (p, p).
    fixed_values
        Parameters held at values the caller gave (``fixed=``); every other model
        parameter keeps its deck value.
    rms_error
        :math:`\\sqrt{RSS/n}` [N].
    relative_rms_error
        ``rms_error`` over the mean measured tow force [-].
    residual_standard_error
        :math:`s = \\sqrt{RSS/(n-p)}` [N], the estimate of the noise level.
    r_squared
        :math:`1 - RSS/\\sum (T_i - \\bar T)^2` [-].
    number_of_points, degrees_of_freedom
        n and n - p.
    converged
        Whether the optimiser met a convergence tolerance.
    optimiser_message, function_evaluations
        What ``scipy.optimize.least_squares`` reported.
    condition_number
        Condition number of :math:`J^T J` with every column of J scaled to unit length
        (independent of the parameters' units; 1 for orthogonal effects).
    warnings, notes
        Problems with the fit (ill-conditioning, a parameter at its bound, no
        convergence), and remarks on how it was set up (parameters dropped).
    measured, predicted
        Measured and fitted tow force per log row [N].
    submerged_weight
        :math:`W'` used [N].
    scenario
        The deck calibrated (with its original coefficients); see :meth:`predict`.
    log_source
        The log's file, if it came from one.
    created
        UTC time of the calibration, ISO 8601.
    """

    model: str
    parameter_names: tuple[str, ...]
    values: dict[str, float]
    standard_errors: dict[str, float]
    confidence_intervals: dict[str, tuple[float, float]]
    covariance: np.ndarray
    correlation: np.ndarray
    fixed_values: dict[str, float]
    rms_error: float
    relative_rms_error: float
    residual_standard_error: float
    r_squared: float
    number_of_points: int
    degrees_of_freedom: int
    converged: bool
    optimiser_message: str
    function_evaluations: int
    condition_number: float
    warnings: tuple[str, ...]
    notes: tuple[str, ...]
    measured: np.ndarray
    predicted: np.ndarray
    submerged_weight: float
    scenario: Scenario
    log_source: Path | None = None
    created: str = ""
    confidence_level: float = CONFIDENCE_LEVEL

    @property
    def residuals(self) -> np.ndarray:
        """Measured minus fitted tow force per row [N]."""
        return self.measured - self.predicted

    @property
    def parameters(self) -> dict[str, float]:
        """Every value the calibrated model uses that differs from the deck: fixed and fitted."""
        return {**self.fixed_values, **self.values}

    def predict(self, depth: Iterable[float] | float, speed: Iterable[float] | float) -> np.ndarray:
        """Tow force of the calibrated lumped model at depth [m] and speed [m/s] [N]."""
        parameters = self.parameters
        if FRICTION not in parameters:
            friction = _deck_friction(self.scenario)
            parameters[FRICTION] = (
                friction
                if friction is not None
                else self.scenario.deck.plough.skids.friction_coefficient
            )
        return lumped_tow_force(self.scenario, depth, speed, parameters)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able summary (non-finite numbers become ``None``)."""
        names = list(self.parameter_names)
        document = {
            "ploughsim_version": __version__,
            "created": self.created,
            "deck": str(self.scenario.source) if self.scenario.source else None,
            "deck_sha256": self.scenario.sha256,
            "tow_log": str(self.log_source) if self.log_source else None,
            "soil_model": self.model,
            "equation": "T = F_h(D, V) + mu (W' + F_v(D, V)), horizontal towline",
            "submerged_weight": self.submerged_weight,
            "parameters": {
                name: {
                    "symbol": SYMBOLS.get(name, name),
                    "value": self.values[name],
                    "standard_error": self.standard_errors[name],
                    "confidence_interval": list(self.confidence_intervals[name]),
                }
                for name in names
            },
            "confidence_level": self.confidence_level,
            "fixed_parameters": dict(self.fixed_values),
            "correlation": {"parameters": names, "matrix": self.correlation.tolist()},
            "covariance": {"parameters": names, "matrix": self.covariance.tolist()},
            "rms_error": self.rms_error,
            "relative_rms_error": self.relative_rms_error,
            "residual_standard_error": self.residual_standard_error,
            "r_squared": self.r_squared,
            "number_of_points": self.number_of_points,
            "degrees_of_freedom": self.degrees_of_freedom,
            "converged": self.converged,
            "optimiser_message": self.optimiser_message,
            "function_evaluations": self.function_evaluations,
            "condition_number": self.condition_number,
            "warnings": list(self.warnings),
            "notes": list(self.notes),
            "units": {
                "submerged_weight": "N",
                "rms_error": "N",
                "residual_standard_error": "N",
                "parameters": "1 (dimensionless)",
            },
        }
        return _json_value(document)

    def summary_text(self) -> str:
        """A few lines for a terminal: estimates, intervals, fit quality, warnings."""
        level = round(100 * self.confidence_level)
        lines = [f"calibration of {self.model} against {self.number_of_points} log rows"]
        for name in self.parameter_names:
            low, high = self.confidence_intervals[name]
            lines.append(
                f"  {name} ({SYMBOLS.get(name, name)}) = {self.values[name]:.6g} "
                f"+/- {self.standard_errors[name]:.3g} (s.e.), {level} % CI [{low:.6g}, {high:.6g}]"
            )
        lines.append(
            f"  RMS error {self.rms_error / 1e3:.4g} kN ({100 * self.relative_rms_error:.3g} % "
            f"of the mean tow force), R^2 = {self.r_squared:.5f}, "
            f"{'converged' if self.converged else 'NOT converged'}"
        )
        lines.extend(f"  note: {note}" for note in self.notes)
        lines.extend(f"  warning: {warning}" for warning in self.warnings)
        return "\n".join(lines)


def _json_value(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(key): _json_value(item) for key, item in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_json_value(item) for item in value]
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    return value


# ---------------------------------------------------------------------------------------
# The fit


def _resolve(
    scenario: Scenario,
    log: TowLog,
    fit: Iterable[str] | None,
    fixed: Mapping[str, float] | None,
) -> tuple[list[str], dict[str, float], dict[str, tuple[float, float]], list[str]]:
    """Names to fit, fixed values, bounds of every parameter, and notes."""
    deck = scenario.deck
    model = str(getattr(deck.soil, "model", type(deck.soil).__name__))
    bounds = {FRICTION: FRICTION_BOUNDS, **_soil_parameters(deck.soil)}
    allowed = ", ".join(bounds)
    notes: list[str] = []

    fixed_values: dict[str, float] = {}
    for given, value in (fixed or {}).items():
        name = _canonical(given)
        if name not in bounds:
            raise CalibrationError(f"fixed: unknown parameter {given!r}; allowed: {allowed}")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise CalibrationError(f"fixed: {name} must be a number, got {value!r}") from None
        lower, upper = bounds[name]
        if not (math.isfinite(number) and lower <= number <= upper):
            raise CalibrationError(
                f"fixed: {name} must be between {lower:g} and {upper:g}, got {value!r}"
            )
        if name != FRICTION:
            # The schema has the last word (strict bounds, cross-field checks).
            section = deck.soil.model_dump()
            section[name] = number
            try:
                type(deck.soil).model_validate(section)
            except ValidationError as error:
                reasons = "; ".join(item["msg"] for item in error.errors(include_url=False))
                raise CalibrationError(
                    f"fixed: {name} = {number:g} is refused: {reasons}"
                ) from None
        fixed_values[name] = number

    if fit is None:
        if model not in DEFAULT_PARAMETERS:
            raise CalibrationError(
                f"calibration of soil model {model!r} is not implemented; supported models: "
                f"{', '.join(SUPPORTED_MODELS)} (for another model, name the [soil] keys "
                f"to fit explicitly, e.g. fit=['friction', ...])"
            )
        defaults = DEFAULT_PARAMETERS[model]
        if model == "wedge_mechanics" and getattr(deck.soil, "kind", None) == "clay":
            defaults = _WEDGE_CLAY_PARAMETERS
        names = [name for name in defaults if name not in fixed_values]
    else:
        if isinstance(fit, str):  # "friction, G_s" as a command line gives it
            fit = [part for part in fit.split(",") if part.strip()]
        names = []
        for given in fit:
            name = _canonical(given)
            if name not in bounds:
                raise CalibrationError(f"fit: unknown parameter {given!r}; allowed: {allowed}")
            if name in fixed_values:
                raise CalibrationError(f"{name} is both fitted and fixed: choose one")
            if name not in names:
                names.append(name)
        if model not in DEFAULT_PARAMETERS:
            notes.append(
                f"soil model {model!r} has no default parameter set; fitted {', '.join(names)} "
                "as asked, through ploughsim.build.soil.soil_model_from_deck"
            )

    if model in ("sand_cathie_wintgens", "wedge_mechanics") and deck.seabed.water_depth <= 0.0:
        for name in [name for name in names if name in _SAND_RATE_ONLY]:
            names.remove(name)
            notes.append(
                f"{name} ({SYMBOLS.get(name, name)}) is not fitted: onshore "
                "(seabed.water_depth = 0) the rate term is zero, so it cannot be identified "
                f"from the log; it keeps its deck value {getattr(deck.soil, name):g}"
            )

    if FRICTION not in names and FRICTION not in fixed_values and _deck_friction(scenario) is None:
        raise CalibrationError(
            "the deck's skid and heel friction coefficients differ and friction is not "
            "fitted: fix it (fixed={'friction': ...}) or fit it"
        )
    plough = deck.plough
    if FRICTION in names and plough.skids.friction_coefficient != plough.heel.friction_coefficient:
        notes.append(
            "the deck has different skid and heel friction; one effective friction is "
            "fitted for both (started from their mean)"
        )

    depth_parameter, speed_parameter = _DEPTH_PARAMETER.get(model), _SPEED_PARAMETER.get(model)
    problems = []
    if np.ptp(log.depth) == 0.0 and FRICTION in names and depth_parameter in names:
        problems.append(
            f"friction (mu) and {depth_parameter} ({SYMBOLS[depth_parameter]}) cannot both be "
            f"fitted: every depth is {log.depth[0]:g} m, so mu W' and the static share term "
            f"are both constant; fix one of them or add rows at other depths"
        )
    if np.ptp(log.speed) == 0.0 and speed_parameter in names:
        problems.append(
            f"{speed_parameter} ({SYMBOLS[speed_parameter]}) cannot be fitted: every speed is "
            f"{log.speed[0]:g} m/s, so the rate effect is not seen; fix it or add rows at "
            "other speeds"
        )
    if problems:
        raise TowLogError("unidentifiable parameters: " + "; ".join(problems))
    return names, fixed_values, bounds, notes


def _current_values(scenario: Scenario, names: Iterable[str]) -> dict[str, float]:
    plough = scenario.deck.plough
    values = {}
    for name in names:
        if name == FRICTION:
            values[name] = 0.5 * (
                plough.skids.friction_coefficient + plough.heel.friction_coefficient
            )
        else:
            values[name] = float(getattr(scenario.deck.soil, name))
    return values


def calibrate(
    scenario: Scenario,
    log: TowLog,
    fit: Iterable[str] | None = None,
    fixed: Mapping[str, float] | None = None,
) -> CalibrationResult:
    r"""Fit the lumped steady tow-force balance to a tow log by bounded least squares.

    .. math:: \min_\theta \sum_i \big[T(D_i, V_i; \theta) - T_i\big]^2,\qquad
              T = F_h(D, V; \theta) + \mu\,\big(W' + F_v(D, V; \theta)\big)

    Parameters
    ----------
    scenario
        The deck: soil model (and the coefficients not fitted), plough weight and
        effective density, water depth.
    log
        Steady tow records (:func:`read_tow_log`).
    fit
        Parameters to fit: ``friction`` and ``[soil]`` keys (symbols such as ``mu``,
        ``G_s``, ``G_d``, ``G_c``, ``lambda`` are accepted), as a sequence or one
        comma-separated string. Default: the model's set of :data:`DEFAULT_PARAMETERS`
        less those in ``fixed``.
    fixed
        Values to hold parameters at, e.g. ``{"friction": 0.45}``; the parameters in
        neither ``fit`` nor ``fixed`` keep their deck values.

    Returns
    -------
    CalibrationResult
        Estimates, standard errors, 95 % confidence intervals (Student t with n - p
        degrees of freedom), correlations, RMS error [N], R², convergence and warnings.

    Raises
    ------
    CalibrationError
        Unsupported soil model without ``fit``, unknown or conflicting parameter names, a
        fixed value out of range.
    TowLogError
        The log cannot determine the fit: fewer rows than twice the number of fitted
        parameters, or a parameter that a constant depth or speed leaves unidentifiable.

    Notes
    -----
    ``scipy.optimize.least_squares`` (trust-region reflective) with bounds: every soil
    coefficient at least 0 and within the deck schema's range, :math:`0 \le \mu \le 2`;
    residuals in N; three-point finite-difference Jacobian; the unknowns scaled by their
    starting values (the deck's) so that all are of order 1 and the steps relative. The
    covariance is the linearised one, :math:`s^2 (J^T J)^{-1}`, with J recomputed at the
    optimum by central differences relative to each estimate; it is not valid for a
    parameter at a bound.
    """
    names, fixed_values, bounds, notes = _resolve(scenario, log, fit, fixed)
    model = _LumpedModel(scenario)
    depth, speed, measured = log.depth, log.speed, log.tow_force
    base = {FRICTION: _deck_friction(scenario) or 0.0, **fixed_values}

    start = _current_values(scenario, names)
    lower = np.array([bounds[name][0] for name in names])
    upper = np.array([bounds[name][1] for name in names])

    def values_of(x: np.ndarray) -> dict[str, float]:
        return {**base, **dict(zip(names, map(float, x), strict=True))}

    # a parameter with no effect on the prediction would make JᵀJ singular: drop it
    x_start = np.clip([start[name] for name in names], lower, upper) if names else np.zeros(0)

    def prediction(x: np.ndarray) -> np.ndarray:
        return model(values_of(x), depth, speed)

    x_start, lower, upper = _drop_ineffective(names, x_start, lower, upper, prediction, notes)
    if not names:
        raise CalibrationError("nothing to fit: every parameter is fixed or has no effect")

    count, parameters = len(log), len(names)
    if count < 2 * parameters:
        raise TowLogError(
            f"the tow log has {count} rows; fitting {parameters} parameters "
            f"({', '.join(names)}) needs at least {2 * parameters} rows (two per parameter)"
        )

    def residual(x: np.ndarray) -> np.ndarray:
        return model(values_of(x), depth, speed) - measured

    # The optimiser works on x / scale, so that every unknown is of order 1: scipy's
    # finite-difference steps are absolute below 1 and would be 6 % of a permeability of
    # 1e-4 m/s. A zero start (G_d = 0 in a deck) has no magnitude to go by: scale 1.
    scale = np.where(x_start > 0.0, x_start, 1.0)
    solution = optimize.least_squares(
        lambda unknowns: residual(unknowns * scale),
        x_start / scale,
        jac="3-point",
        bounds=(lower / scale, upper / scale),
        method="trf",
        ftol=1e-12,
        xtol=1e-12,
        gtol=1e-12,
        max_nfev=200 * (parameters + 1),
    )
    estimate = np.clip(solution.x * scale, lower, upper)
    predicted = model(values_of(estimate), depth, speed)
    residuals = measured - predicted
    # The statistics get their own Jacobian with steps relative to the estimate, accurate
    # enough that exactly collinear parameters show as a near-singular JᵀJ.
    jacobian = _jacobian(residual, estimate, lower, upper, scale)
    degrees = count - parameters
    residual_sum = float(residuals @ residuals)
    variance = residual_sum / degrees

    covariance, condition, weakest = _covariance(jacobian, variance)
    standard_errors = np.sqrt(np.clip(np.diag(covariance), 0.0, None))
    standard_errors[~np.isfinite(np.diag(covariance))] = np.inf
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = covariance / np.outer(standard_errors, standard_errors)
    determined = np.isfinite(standard_errors) & (standard_errors > 0.0)
    correlation[determined, determined] = 1.0  # exactly, not 1 +/- rounding
    warnings = _conditioning_and_bound_warnings(names, condition, weakest, solution, estimate)
    converged = solution.status > 0
    if not converged:
        warnings.append(f"the optimiser did not converge: {solution.message}")
    elif not (math.isfinite(residual_sum) and np.all(np.isfinite(predicted))):
        # least_squares stops "converged" at once when the cost overflows: not a fit
        converged = False
        warnings.append(
            "the fit failed: the residuals are not finite numbers (the log's tow forces "
            "are far outside what the model can predict)"
        )

    quantile = float(stats.t.ppf(0.5 + CONFIDENCE_LEVEL / 2.0, degrees))
    total = float(np.sum((measured - measured.mean()) ** 2))
    rms = math.sqrt(residual_sum / count)
    return CalibrationResult(
        model=str(getattr(scenario.deck.soil, "model", type(scenario.deck.soil).__name__)),
        parameter_names=tuple(names),
        values={name: float(value) for name, value in zip(names, estimate, strict=True)},
        standard_errors=dict(zip(names, map(float, standard_errors), strict=True)),
        confidence_intervals={
            name: (float(value - quantile * error), float(value + quantile * error))
            for name, value, error in zip(names, estimate, standard_errors, strict=True)
        },
        covariance=covariance,
        correlation=correlation,
        fixed_values=fixed_values,
        rms_error=rms,
        relative_rms_error=rms / float(measured.mean()),
        residual_standard_error=math.sqrt(variance),
        r_squared=1.0 - residual_sum / total if total > 0.0 else math.nan,
        number_of_points=count,
        degrees_of_freedom=degrees,
        converged=bool(converged),
        optimiser_message=str(solution.message),
        function_evaluations=int(solution.nfev),
        condition_number=condition,
        warnings=tuple(warnings),
        notes=tuple(notes),
        measured=np.array(measured),
        predicted=predicted,
        submerged_weight=model.submerged_weight,
        scenario=scenario,
        log_source=log.source,
        created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    )


def _drop_ineffective(names, x_start, lower, upper, prediction, notes):
    """Drop the parameters with no effect at all on the prediction, with a note each.

    A rate coefficient when every speed is below the clay reference speed, or a
    cavitation cap behind a zero G_d, would make JᵀJ singular; each parameter is stepped
    by 10 % (at least 1e-3, or to its lower bound when the step would pass the upper) and
    dropped when the prediction does not change at all. ``names`` and ``notes`` are
    changed in place; returns the start and bounds of the parameters kept.
    """
    reference = prediction(x_start)
    for index, name in reversed(list(enumerate(names))):
        trial = x_start.copy()
        step = max(0.1 * abs(trial[index]), 1e-3)
        trial[index] = trial[index] + step if trial[index] + step <= upper[index] else lower[index]
        if np.array_equal(prediction(trial), reference):
            notes.append(
                f"{name} is not fitted: it has no effect on the predicted tow force for this "
                "deck and log; it keeps its deck value"
            )
            del names[index]
            x_start = np.delete(x_start, index)
            lower, upper = np.delete(lower, index), np.delete(upper, index)
    return x_start, lower, upper


def _conditioning_and_bound_warnings(names, condition, weakest, solution, estimate) -> list[str]:
    """Warnings for an ill-conditioned JᵀJ and for estimates at a bound."""
    warnings: list[str] = []
    if condition > CONDITION_WARNING_THRESHOLD:
        poorly = [names[index] for index in weakest]
        warnings.append(
            f"JᵀJ is ill-conditioned (condition number {condition:.3g} > "
            f"{CONDITION_WARNING_THRESHOLD:g} with unit-length columns): the log does not "
            f"determine {', '.join(poorly)} independently; their standard errors are "
            "unreliable - fix one of them or extend the log's range of depth and speed"
        )
    for index, name in enumerate(names):
        if solution.active_mask[index] != 0:
            bound = "lower" if solution.active_mask[index] < 0 else "upper"
            warnings.append(
                f"{name} is at its {bound} bound {estimate[index]:g}: its standard error and "
                "confidence interval assume an interior optimum and are not valid"
            )
    return warnings


def _jacobian(
    function: Callable[[np.ndarray], np.ndarray],
    x: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """Finite-difference Jacobian, second order, with steps relative to each parameter.

    Central differences inside the bounds, the one-sided three-point formulas at a bound
    (the model may not be defined beyond it, a negative coefficient for example).
    """
    centre = function(x)
    jacobian = np.empty((centre.size, x.size))
    for index in range(x.size):
        # eps^(1/3) balances truncation and rounding error of a central difference; the
        # floor keeps a step for a parameter that sits at 0.
        step = _RELATIVE_STEP * max(abs(x[index]), 1e-6 * scale[index])
        offset = np.zeros(x.size)
        offset[index] = step
        if lower[index] <= x[index] - step and x[index] + step <= upper[index]:
            difference = function(x + offset) - function(x - offset)
        elif x[index] + 2.0 * step <= upper[index]:
            difference = -3.0 * centre + 4.0 * function(x + offset) - function(x + 2.0 * offset)
        else:
            difference = 3.0 * centre - 4.0 * function(x - offset) + function(x - 2.0 * offset)
        jacobian[:, index] = difference / (2.0 * step)
    return jacobian


def _covariance(jacobian: np.ndarray, variance: float) -> tuple[np.ndarray, float, list[int]]:
    """Covariance :math:`s^2 (J^T J)^{-1}`, condition number, least-determined parameters.

    J is scaled to unit column norms before the decomposition, so that the condition
    number measures how nearly the parameters' effects on T are collinear, not how
    different their units are (Belsley et al. 1980); the parameters with a component of
    at least 0.3 in the right singular vector of the smallest singular value are the
    poorly determined ones.
    """
    parameters = jacobian.shape[1]
    norms = np.linalg.norm(jacobian, axis=0)
    if np.any(norms == 0.0):
        covariance = np.full((parameters, parameters), np.nan)
        return covariance, math.inf, [int(i) for i in np.flatnonzero(norms == 0.0)]
    _, singular, right = np.linalg.svd(jacobian / norms, full_matrices=False)
    weakest_direction = np.abs(right[-1])
    weakest = [int(i) for i in np.argsort(-weakest_direction) if weakest_direction[i] >= 0.3]
    if singular[-1] <= singular[0] * 1e-15:
        covariance = np.full((parameters, parameters), np.nan)
        return covariance, math.inf, weakest
    condition = float((singular[0] / singular[-1]) ** 2)
    scaled_inverse = (right.T / singular**2) @ right
    covariance = variance * scaled_inverse / np.outer(norms, norms)
    return covariance, condition, weakest
