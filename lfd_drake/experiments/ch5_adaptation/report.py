"""The adaptation experiment's own section of a run's report page: each session's first and
last five repetitions side by side (:mod:`lfd_drake.reporting.sessions`)."""

from lfd_drake.reporting.sessions import report_sections  # noqa: F401
