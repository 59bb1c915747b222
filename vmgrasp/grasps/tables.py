"""Markdown tables of the registry (pre-grasp fields, parameter choices), so that the
docs repeat no number by hand: docs/pregrasp.md embeds :func:`registry_markdown` and a
test checks that it is current (``vmgrasp grasps --markdown`` prints it)."""

from __future__ import annotations

from vmgrasp.grasps.registry import entries


def _value(value: object) -> str:
    if isinstance(value, dict):
        return ", ".join(f"{k.removeprefix('rh_')} {_value(v)}" for k, v in value.items())
    if isinstance(value, tuple):
        return "(" + ", ".join(f"{v:g}" for v in value) + ")" if len(value) < 6 else (
            f"{value[0]:g} to {value[-1]:g} ({len(value)} values)"
        )  # fmt: skip
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def registry_markdown() -> str:
    """One section per grasp type: its pre-grasp fields and the parameters the project chose."""
    lines: list[str] = []
    for entry in entries():
        lines += [
            f"### {entry.name}: {entry.title}",
            "",
            f"Pre-grasp `{type(entry.pregrasp).__name__}` (override with `--pregrasp NAME=VALUE`):",
            "",
            "| field | unit | default | what it is |",
            "|---|---|---|---|",
        ]
        for f in entry.pregrasp.describe():
            lines.append(f"| `{f['name']}` | {f['unit']} | {_value(f['default'])} | {f['doc']} |")
        lines += ["", "Parameters chosen by the project (the rest is the paper's table, `--param NAME=VALUE`):", ""]
        lines += ["| parameter | value | how it was chosen |", "|---|---|---|"]
        for name, value in entry.project_params.items():
            lines.append(f"| `{name}` | {value:g} | {entry.project_sources[name]} |")
        lines.append("")
    return "\n".join(lines)
