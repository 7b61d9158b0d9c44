r"""Lognormal random fields of a soil parameter along KP, one per ground unit.

Within a unit the parameter is :math:`X(s) = \bar X\, m(s)` with the multiplier

.. math::

    \ln m(s) = -\tfrac12\sigma_{\ln}^2 + \sigma_{\ln} Z(s), \qquad
    \sigma_{\ln}^2 = \ln(1 + V^2),

so that :math:`X` is lognormal with mean :math:`\bar X` (the unit's best estimate) and
coefficient of variation :math:`V`. :math:`Z` is a stationary standard Gaussian field
with the Markov (exponential) correlation

.. math:: \rho(\tau) = \exp(-2|\tau|/\theta),

:math:`\theta` the scale of fluctuation (Vanmarcke 1977; the "correlation length" of
Phoon & Kulhawy 1999). On stations a distance :math:`\Delta` apart it is generated
exactly as the first-order autoregression
:math:`Z_{i+1} = a Z_i + \sqrt{1-a^2}\,\varepsilon_i`, :math:`a = e^{-2\Delta/\theta}`,
which has that correlation at every lag. Units are independent of one another (a unit
boundary is a change of geology).

Defaults (``route.units[].coefficient_of_variation = 0.3``,
``correlation_length = 30 m``): Phoon & Kulhawy (1999) report COVs of 0.1-0.55 for
undrained shear strength from laboratory and field tests and horizontal scales of
fluctuation of tens of metres (their Table 6: 14-50 m for CPT-derived properties); the
issue's working range is COV 0.25-0.40 and 20-40 m [Phoon, K.-K. & Kulhawy, F. H. (1999),
Characterization of geotechnical variability, Canadian Geotechnical Journal 36(4),
612-624; Vanmarcke, E. H. (1977), Probabilistic modeling of soil profiles, J. Geotech.
Eng. Div. ASCE 103(11), 1227-1246].

Each realisation draws from its own stream, ``numpy.random.SeedSequence([seed, k])``:
realisation k is the same whatever the number of realisations or workers.
"""

from __future__ import annotations

import numpy as np


def standard_markov_field(kp: np.ndarray, scale: float, generator: np.random.Generator):
    """A standard Gaussian field with correlation exp(-2|tau|/scale) at the KPs [m]."""
    field = np.empty(kp.size)
    if kp.size == 0:
        return field
    field[0] = generator.standard_normal()
    for index in range(1, kp.size):
        a = np.exp(-2.0 * (kp[index] - kp[index - 1]) / scale)
        field[index] = a * field[index - 1] + np.sqrt(1.0 - a * a) * generator.standard_normal()
    return field


def log_multiplier_field(
    kp: np.ndarray, unit: np.ndarray, units, seed: int, realisation: int
) -> np.ndarray:
    """ln m at every station for one realisation (zero in units without a parameter)."""
    generator = np.random.default_rng(np.random.SeedSequence([seed, realisation]))
    log_multiplier = np.zeros(kp.size)
    for index, section in enumerate(units):
        here = np.flatnonzero(unit == index)
        # drawn for every unit, so that a unit's field does not depend on its neighbours'
        field = standard_markov_field(kp[here], section.correlation_length, generator)
        if section.parameter is None or section.coefficient_of_variation == 0.0:
            continue
        sigma = np.sqrt(np.log1p(section.coefficient_of_variation**2))
        log_multiplier[here] = -0.5 * sigma**2 + sigma * field
    return log_multiplier
