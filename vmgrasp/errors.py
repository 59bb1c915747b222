"""The root exception of vmgrasp and its subclasses.

Every error the library raises on purpose derives from :class:`VmgraspError`, so a
caller (and the CLI) can catch one type and print its one-line message.
"""

from __future__ import annotations

from collections.abc import Iterable


class VmgraspError(Exception):
    """Root of all errors raised by vmgrasp on purpose."""


class TemplateError(VmgraspError, ValueError):
    """A template has a size or pose that is invalid or that the hand cannot grasp."""


class ParameterError(VmgraspError, ValueError):
    """A planner parameter is unknown or has an invalid value."""


class UnknownNameError(VmgraspError, LookupError):
    """A name (template kind, grasp type, parameter, axis ...) is not known.

    The message lists the names that exist.
    """

    def __init__(self, what: str, name: str, known: Iterable[str]) -> None:
        self.what = what
        self.name = name
        self.known = tuple(known)
        super().__init__(f"unknown {what} {name!r}; known: {', '.join(self.known)}")

    def __str__(self) -> str:  # LookupError would otherwise quote the message
        return self.args[0]


class PlanFileError(VmgraspError):
    """A plan file cannot be read: not JSON, wrong format version, missing or bad fields."""


class PlanningError(VmgraspError):
    """The planning simulation failed: it diverged, went unstable or started in contact."""


class SegmentationError(VmgraspError):
    """No table or no object could be segmented from a camera's point cloud."""
