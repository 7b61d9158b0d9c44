"""The build layer: the only code that reads deck sections.

It compiles a validated :class:`~ploughsim.deck.loader.Scenario` into the model layer's
plain, frozen objects (:func:`build_plough_model`), so that nothing below it knows the
deck and nothing above it reaches back into the deck for a value the model holds.
"""

from ploughsim.build.plough_model import build_plough_model

__all__ = ["build_plough_model"]
