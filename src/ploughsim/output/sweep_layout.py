"""The layout of a sweep's Dataset that both its writer and its readers rely on.

The studies write ``sweep.nc`` (:mod:`ploughsim.studies.sweep`) and the report reads it
(:mod:`ploughsim.report.study_plots`); the names they share live here, below both, so that
the report need not import the studies.
"""

#: Per-case variables of the Dataset, next to the swept axes and the case's outputs; case
#: functions may not use these output names.
CASE_VARIABLES = ("status", "failure_reason", "wall_time")
