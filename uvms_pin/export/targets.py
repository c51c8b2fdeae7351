"""``export_model``: one model out to one target, with its report, written atomically.

Targets: ``uuv-urdf`` (:mod:`uvms_pin.export.uuv_urdf`), ``gz-sdf``
(:mod:`uvms_pin.export.gz_sdf`) and ``mjcf`` (:mod:`uvms_pin.export.mjcf`). Beside ``FILE``
go ``FILE.report.json`` and ``FILE.report.md`` (:mod:`uvms_pin.export.report`). Nothing
is written unless every file can be made; an existing file is replaced only with
``force``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from uvms_pin._files import atomic_write_texts, json_text
from uvms_pin.export.errors import ExportModelError
from uvms_pin.export.fit import FitRange
from uvms_pin.export.report import report_markdown
from uvms_pin.system import UVMS

__all__ = ["TARGETS", "ExportResult", "export_model", "report_paths"]

TARGETS = ("uuv-urdf", "gz-sdf", "mjcf")
"""The export targets."""


@dataclass(frozen=True)
class ExportResult:
    """What :func:`export_model` wrote.

    Attributes:
        path: The model file.
        report_json: The report as JSON.
        report_md: The report as markdown.
        report: The report document.
    """

    path: Path
    report_json: Path
    report_md: Path
    report: dict


def report_paths(path: Path) -> tuple[Path, Path]:
    """``(FILE.report.json, FILE.report.md)``."""
    return path.with_name(path.name + ".report.json"), path.with_name(path.name + ".report.md")


def export_model(uvms: UVMS, target: str, path: str | Path, *, force: bool = False,
                 fit_range: FitRange | None = None, collisions: str | None = None
                 ) -> ExportResult:
    """Export ``uvms`` to ``target`` at ``path``, with its report beside it.

    Args:
        uvms: The model.
        target: One of :data:`TARGETS`.
        path: The model file to write.
        force: Replace existing files.
        fit_range: The fit's velocity range (default :class:`FitRange`).
        collisions: gz-sdf only: ``"buoyancy"`` (default: one non-colliding sphere per
            link holding its volume and centre of buoyancy, the source's collisions
            dropped) or ``"source"`` (the source's collisions kept, gz's buoyancy theirs);
            :mod:`uvms_pin.export.gz_sdf`.

    Raises:
        ExportModelError: an unknown target, a term the target cannot hold, an existing
            file without ``force``, ``collisions`` for another target than gz-sdf or not
            one of the two; nothing is written.
        ExportError: a file cannot be written (then none is: the old files are kept).
    """
    if target not in TARGETS:
        raise ExportModelError(f"target {target!r} is not one of {list(TARGETS)}")
    if collisions is not None and target != "gz-sdf":
        raise ExportModelError(f"collisions {collisions!r}: only the gz-sdf target takes it "
                               f"(target {target!r})")
    path = Path(path)
    fit_range = fit_range or FitRange()
    json_path, md_path = report_paths(path)
    existing = [str(p) for p in (path, json_path, md_path) if p.exists()]
    if existing and not force:
        raise ExportModelError(f"{existing[0]} exists; pass force (--force) to replace it")
    header = (f" Exported by uvms-pin (uvms export-model --to {target}) from "
              f"{uvms.description.source.label}; report: {md_path.name} ")
    if target == "uuv-urdf":
        from uvms_pin.export.uuv_target import export_uuv_urdf

        text, doc = export_uuv_urdf(uvms, path, fit_range, header)
    elif target == "gz-sdf":
        from uvms_pin.export.gz_target import export_gz_sdf

        text, doc = export_gz_sdf(uvms, path, fit_range, header, collisions or "buoyancy")
    else:
        from uvms_pin.export.mjcf_target import export_mjcf

        text, doc = export_mjcf(uvms, fit_range, header)
    doc = {"model": uvms.description.robot_name, "file": path.name, **doc}
    atomic_write_texts([(json_path, json_text(doc, what=json_path.name)),
                        (md_path, report_markdown(doc)), (path, text)])  # all or none
    return ExportResult(path, json_path, md_path, doc)
