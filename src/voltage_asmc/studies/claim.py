"""A study's result folder: claim it for one study, or check that it holds that very
study (``--resume``), from the marker file ``DIR/<kind>.yaml`` of its identity."""

from __future__ import annotations

from pathlib import Path

import yaml

from ..errors import ConfigError, option
from ..results.atomic import atomic_write_text
from ..results.outputs import write_manifest


def claim_folder(out: Path, kind: str, ident: dict, resume: bool, same: str) -> None:
    """Write ``DIR/<kind>.yaml`` (``ident``: what makes the study this one) and the
    manifest; or, when it exists, refuse without ``resume`` and refuse a different study
    (``same``: what ``--resume`` needs, e.g. "the same sweep file and base config")."""
    marker = out / f"{kind}.yaml"
    out_opt, resume_opt = option("--out", "out_dir"), option("--resume", "resume=True")
    if marker.is_file():
        old = yaml.safe_load(marker.read_text())
        if not resume:
            raise ConfigError(
                f"{out} already holds a {kind}; pass {resume_opt} to finish it, or choose "
                f"another {out_opt}",
                out_opt,
            )
        if old != ident:
            changed = sorted(k for k in ident if (old or {}).get(k) != ident[k])
            raise ConfigError(
                f"{out} holds a different {kind} (changed: {', '.join(changed)}); "
                f"{resume_opt} needs {same}, or choose another {out_opt}",
                out_opt,
            )
        return
    atomic_write_text(marker, yaml.safe_dump(ident, sort_keys=False))
    write_manifest(out, kind)
