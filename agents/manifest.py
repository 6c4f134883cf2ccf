"""The checkpoint manifest: each checkpoint's files with their sizes and SHA-256, written after the files and
checked before any of them is read.

``checkpoints/manifest.json`` maps a checkpoint stem (``model_8192``) to ``{"timesteps": ..., "files":
{name: {"bytes": ..., "sha256": ...}}}``. A checkpoint is *intact* when every file it lists exists with its
recorded size and digest, and it lists the files the run needs (the VecNormalize state when the config
normalizes, the replay buffer for off-policy algorithms). A resume reads the newest intact checkpoint and
names every newer one it skipped and why; it never unpickles a file the manifest does not vouch for without
saying so (SB3's zips and ``.pkl`` files run pickled code when loaded).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

MANIFEST = "manifest.json"
_STEM = re.compile(r"model_(\d+)")


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_manifest(folder: Path) -> dict[str, Any]:
    """The manifest of ``folder`` (``{}`` when there is none or it is unreadable: then nothing is vouched for)."""
    path = folder / MANIFEST
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def record(folder: Path, stem: str, timesteps: int, files: list[Path]) -> None:
    """Add checkpoint ``stem`` (its ``files``, already written, inside ``folder``; recorded by their paths
    relative to it) to the manifest, atomically."""
    data = read_manifest(folder)
    data[stem] = {"timesteps": int(timesteps),
                  "files": {p.relative_to(folder).as_posix(): {"bytes": p.stat().st_size, "sha256": sha256(p)}
                            for p in files}}
    tmp = folder / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True), encoding="utf-8")
    os.replace(tmp, folder / MANIFEST)


@dataclass(frozen=True)
class Checkpoint:
    """One intact checkpoint: the model zip, its optional companions, and the steps it holds."""

    model: Path
    timesteps: int
    vecnormalize: Path | None
    replay_buffer: Path | None
    verified: bool  # False: an old run folder without a manifest (nothing could be checked)


def problems(folder: Path, stem: str, entry: dict[str, Any], needs: tuple[str, ...]) -> list[str]:
    """What is wrong with checkpoint ``stem`` (empty: intact). ``needs``: companion suffixes it must have."""
    out = []
    files = entry.get("files", {})
    for suffix in needs:
        if f"{stem}{suffix}" not in files:
            out.append(f"{stem}{suffix} was not written")
    for name, want in files.items():
        path = folder / name
        if not path.is_file():
            out.append(f"{name} is missing")
        elif path.stat().st_size != want.get("bytes"):
            out.append(f"{name} has {path.stat().st_size} bytes, {want.get('bytes')} were written")
        elif sha256(path) != want.get("sha256"):
            out.append(f"{name} does not match its SHA-256")
    return out


def newest_verified(folder: Path, manifest: dict[str, Any], prefix: str, needs: tuple[str, ...],
                    skipped: list[str]) -> tuple[str, int] | None:
    """``(stem, timesteps)`` of the newest checkpoint named ``<prefix>...`` in ``manifest`` whose files all
    match it (``None``: none); a line saying why is appended to ``skipped`` for each newer one."""
    entries = [(stem, e) for stem, e in manifest.items() if stem.startswith(prefix)]
    for stem, entry in sorted(entries, key=lambda kv: int(kv[1].get("timesteps", -1)), reverse=True):
        bad = problems(folder, stem, entry, needs)
        if not bad:
            return stem, int(entry["timesteps"])
        skipped.append(f"{stem}: " + "; ".join(bad[:3]) + (f" (and {len(bad) - 3} more)" if len(bad) > 3 else ""))
    return None


def newest_intact(folder: Path, needs: tuple[str, ...]) -> tuple[Checkpoint, list[str]]:
    """The newest intact checkpoint in ``folder`` and a line for each newer one skipped (why).

    Without a manifest (a run folder written before manifests existed) the newest ``model_<steps>.zip``
    with its needed companions is returned unverified. ``ValueError`` when none is usable.
    """
    manifest = read_manifest(folder)
    skipped: list[str] = []
    if manifest:
        on_disk = {m.group(0): int(m.group(1)) for p in folder.glob("model_*.zip")
                   if (m := _STEM.fullmatch(p.stem)) is not None}
        for stem in sorted(set(on_disk) - set(manifest), key=on_disk.__getitem__, reverse=True):
            skipped.append(f"{stem}.zip is not in the manifest (a checkpoint interrupted while being written)")
        found = newest_verified(folder, manifest, "model_", needs, skipped)
        if found is not None:
            return _checkpoint(folder, found[0], found[1], needs, True), skipped
        raise ValueError(f"--resume: no intact checkpoint in {str(folder)!r}: " + " | ".join(skipped))
    candidates = sorted(((int(m.group(1)), m.group(0)) for p in folder.glob("model_*.zip")
                         if (m := _STEM.fullmatch(p.stem)) is not None), reverse=True)
    for steps, stem in candidates:
        missing = [f"{stem}{s}" for s in needs if not (folder / f"{stem}{s}").is_file()]
        if missing:
            skipped.append(f"{stem}: {', '.join(missing)} missing")
            continue
        return _checkpoint(folder, stem, steps, needs, False), skipped
    raise ValueError(f"--resume: no checkpoint in {str(folder)!r}" + (": " + " | ".join(skipped) if skipped else ""))


def _checkpoint(folder: Path, stem: str, steps: int, needs: tuple[str, ...], verified: bool) -> Checkpoint:
    vn = folder / f"{stem}_vecnormalize.pkl"
    rb = folder / f"{stem}_replay_buffer.pkl"
    return Checkpoint(folder / f"{stem}.zip", steps, vn if vn.is_file() else None,
                      rb if rb.is_file() and "_replay_buffer.pkl" in needs else None, verified)
