"""Everyday objects: the shipped set and user meshes (catalog), and template fitting.

They produce templates and physical objects; they never plan (an import contract checks
that nothing here loads vmgrasp.planning).
"""

from __future__ import annotations

from vmgrasp.objects.catalog import EverydayObject, describe, load, load_set, names, objects_folder, with_properties
from vmgrasp.objects.fit import TemplateCandidate, TemplateFit, fit_template

__all__ = [
    "EverydayObject",
    "TemplateCandidate",
    "TemplateFit",
    "describe",
    "fit_template",
    "load",
    "load_set",
    "names",
    "objects_folder",
    "with_properties",
]
