"""Route burial assessment: tow force, achievable depth of lowering, speed and duration
along KP, with low / best / high estimates and Monte Carlo (``ploughsim route``).

Not the route-*following* controller (:mod:`ploughsim.control.route`): this package
assesses a whole surveyed route, station by station. See docs/route-assessment.md.
"""
