"""The checkpoint manifest: each checkpoint's files with their sizes and SHA-256, written after the files and
checked before any of them is read.

``checkpoints/manifest.json`` maps a checkpoint stem (``model_8192``) to ``{"timesteps": ..., "files":
{name: {"bytes": ..., "sha256": ...}}}``. A checkpoint is *intact* when every file it lists exists with its
recorded size and digest, and it lists the files the run needs (the VecNormalize state when the config
normalizes, the replay buffer for off-policy algorithms). A resume reads the newest intact checkpoint and
names every newer one it skipped and why; it never unpickles a file the manifest does not vouch for without
saying so (SB3's zips and ``.pkl`` files run pickled code when loaded).

A folder whose manifest is missing or unreadable (not UTF-8 JSON, not a mapping, no entry) is checked file by
file without unpickling anything (:func:`damage`: the zip's CRCs, the pickle's opcodes, the arrays of an
``.npz``): a truncated checkpoint is skipped, naming it, for an older intact one. The first checkpoint then
recorded keeps the older ones: the intact checkpoints on disk are entered with ``"verified": false`` (their
digests taken then, not when they were written), and an unreadable manifest is kept as
``manifest.json.damaged``.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import pickletools
import re
import zipfile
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


def load(folder: Path) -> tuple[dict[str, Any], str | None]:
    """The manifest of ``folder`` and what is wrong with it: ``({}, None)`` when there is none, ``({},
    why)`` when it cannot be used (not UTF-8 JSON, not a mapping, no checkpoint in it)."""
    path = folder / MANIFEST
    if not path.exists():
        return {}, None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as exc:
        return {}, f"is not UTF-8 text (byte {exc.start})"
    except ValueError as exc:
        return {}, f"is not valid JSON ({exc})"
    except OSError as exc:
        return {}, f"cannot be read ({exc.strerror or exc})"
    if not isinstance(data, dict):
        return {}, f"is a JSON {type(data).__name__}, not a mapping of checkpoints"
    if not data:
        return {}, "lists no checkpoint"
    return data, None


def read_manifest(folder: Path) -> dict[str, Any]:
    """The manifest of ``folder`` (``{}`` when there is none or it is unreadable: then nothing is vouched for)."""
    return load(folder)[0]


def _write(folder: Path, data: dict[str, Any]) -> None:
    path = folder / MANIFEST
    tmp = path.with_name(f"{MANIFEST}.{os.getpid()}.tmp")  # this process's own: never another's half-written file
    try:
        tmp.write_text(json.dumps(data, indent=1, sort_keys=True), encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc


def _entry(folder: Path, timesteps: int, files: list[Path], verified: bool = True) -> dict[str, Any]:
    out: dict[str, Any] = {
        "timesteps": int(timesteps),
        "files": {p.relative_to(folder).as_posix(): {"bytes": p.stat().st_size, "sha256": sha256(p)} for p in files}}
    if not verified:
        out["verified"] = False  # entered from the disk (the manifest was missing or unreadable), not at writing
    return out


def on_disk(folder: Path) -> dict[str, int]:
    """``{stem: timesteps}`` of the ``model_<steps>.zip`` files in ``folder``."""
    return {m.group(0): int(m.group(1)) for p in folder.glob("model_*.zip") if (m := _STEM.fullmatch(p.stem))}


def record(folder: Path, stem: str, timesteps: int, files: list[Path]) -> None:
    """Add checkpoint ``stem`` (its ``files``, already written, inside ``folder``; recorded by their paths
    relative to it) to the manifest, atomically.

    When the manifest is missing or unreadable, the intact checkpoints already on disk (:func:`damage` finds
    nothing wrong with their files) are entered too, unverified: a resume from a folder without a usable
    manifest never drops the older checkpoints. An unreadable manifest is kept as ``manifest.json.damaged``."""
    data, problem = load(folder)
    if not data:
        for old, steps in on_disk(folder).items():
            if old != stem and not damage_of_checkpoint(folder, old):
                data[old] = _entry(folder, steps, _files_of(folder, old), verified=False)
        if problem is not None and (folder / MANIFEST).exists():
            os.replace(folder / MANIFEST, folder / (MANIFEST + ".damaged"))
    data[stem] = _entry(folder, timesteps, files)
    _write(folder, data)


def _files_of(folder: Path, stem: str) -> list[Path]:
    """The files of checkpoint ``stem`` on disk: its zip and every companion named ``<stem>_*``."""
    return [folder / f"{stem}.zip", *sorted(p for p in folder.glob(f"{stem}_*") if ".tmp" not in p.name)]


def damage(path: Path) -> str | None:
    """What is wrong with a checkpoint or run file, found without unpickling it (``None``: nothing found): an
    empty file; a ``.zip`` that is not a readable SB3 model zip (truncated) or fails its CRCs; a ``.pkl`` whose pickle
    opcodes do not parse to their end (truncated or not a pickle); an ``.npz`` whose arrays do not load."""
    try:
        size = path.stat().st_size
        if size == 0:
            return f"{path.name} is empty"
        if path.suffix == ".zip":
            with zipfile.ZipFile(path) as zf:
                if "data" not in zf.namelist():  # a truncated SB3 zip can read as the torch zip stored inside it
                    return f"{path.name} is not a whole Stable-Baselines3 model zip (no 'data' member: truncated?)"
                bad = zf.testzip()
            return None if bad is None else f"{path.name}: its member {bad!r} fails its CRC"
        if path.suffix == ".pkl":
            with open(path, "rb") as fh:
                for _ in pickletools.genops(fh):
                    pass
            return None
        if path.suffix == ".npz":
            import numpy as np

            with np.load(path, allow_pickle=False) as data:
                for key in data.files:
                    data[key]
            return None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, zipfile.LargeZipFile) as exc:
        kind = {".zip": "a readable zip", ".pkl": "a complete pickle", ".npz": "a readable .npz"}.get(path.suffix, "")
        return f"{path.name} is not {kind or 'readable'} (truncated or damaged: {type(exc).__name__}: {exc})"[:300]
    return None


def damage_of_checkpoint(folder: Path, stem: str, needs: tuple[str, ...] = ()) -> list[str]:
    """What is wrong with checkpoint ``stem`` on disk, without a manifest: its needed companions missing, and
    the :func:`damage` of each of its files."""
    out = [f"{stem}{s} is missing" for s in needs if not (folder / f"{stem}{s}").is_file()]
    return out + [d for p in _files_of(folder, stem) if p.is_file() and (d := damage(p)) is not None]


@dataclass(frozen=True)
class Checkpoint:
    """One intact checkpoint: the model zip, its optional companions, and the steps it holds."""

    model: Path
    timesteps: int
    vecnormalize: Path | None
    replay_buffer: Path | None
    verified: bool  # False: no usable manifest vouched for it when it was written (its files were not checked)


def problems(folder: Path, stem: str, entry: Any, needs: tuple[str, ...]) -> list[str]:
    """What is wrong with checkpoint ``stem`` (empty: intact). ``needs``: companion suffixes it must have."""
    files = entry.get("files") if isinstance(entry, dict) else None
    if not isinstance(files, dict) or not all(isinstance(w, dict) for w in files.values()) \
            or not isinstance(entry.get("timesteps"), int):
        return [f"its manifest entry is malformed ({str(entry)[:80]})"]
    out = []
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


def _steps(entry: Any) -> int:
    steps = entry.get("timesteps") if isinstance(entry, dict) else None
    return steps if isinstance(steps, int) else -1


def newest_verified(folder: Path, manifest: dict[str, Any], prefix: str, needs: tuple[str, ...],
                    skipped: list[str]) -> tuple[str, int] | None:
    """``(stem, timesteps)`` of the newest checkpoint named ``<prefix>...`` in ``manifest`` whose files all
    match it (``None``: none); a line saying why is appended to ``skipped`` for each newer one."""
    entries = [(stem, e) for stem, e in manifest.items() if stem.startswith(prefix)]
    for stem, entry in sorted(entries, key=lambda kv: _steps(kv[1]), reverse=True):
        bad = problems(folder, stem, entry, needs)
        if not bad:
            return stem, int(entry["timesteps"])
        skipped.append(f"{stem}: " + "; ".join(bad[:3]) + (f" (and {len(bad) - 3} more)" if len(bad) > 3 else ""))
    return None


def newest_intact(folder: Path, needs: tuple[str, ...]) -> tuple[Checkpoint, list[str]]:
    """The newest intact checkpoint in ``folder`` and a line for each newer one skipped (why).

    Without a usable manifest (a run folder written before manifests existed, or one whose manifest is
    damaged: :func:`load`) the newest ``model_<steps>.zip`` whose needed companions exist and whose files
    show no :func:`damage` is returned unverified. ``ValueError`` when none is usable.
    """
    manifest, _ = load(folder)
    skipped: list[str] = []
    if manifest:
        disk = on_disk(folder)
        for stem in sorted(set(disk) - set(manifest), key=disk.__getitem__, reverse=True):
            skipped.append(f"{stem}.zip is not in the manifest (a checkpoint interrupted while being written)")
        found = newest_verified(folder, manifest, "model_", needs, skipped)
        if found is not None:
            vouched = manifest[found[0]].get("verified", True) is not False
            return _checkpoint(folder, found[0], found[1], needs, vouched), skipped
        raise ValueError(f"--resume: no intact checkpoint in {str(folder)!r}: " + " | ".join(skipped))
    for stem, steps in sorted(on_disk(folder).items(), key=lambda kv: kv[1], reverse=True):
        bad = damage_of_checkpoint(folder, stem, needs)
        if bad:
            skipped.append(f"{stem}: " + "; ".join(bad[:3]) + (f" (and {len(bad) - 3} more)" if len(bad) > 3 else ""))
            continue
        return _checkpoint(folder, stem, steps, needs, False), skipped
    raise ValueError(f"--resume: no checkpoint in {str(folder)!r}" + (": " + " | ".join(skipped) if skipped else ""))


def _checkpoint(folder: Path, stem: str, steps: int, needs: tuple[str, ...], verified: bool) -> Checkpoint:
    vn = folder / f"{stem}_vecnormalize.pkl"
    rb = folder / f"{stem}_replay_buffer.pkl"
    return Checkpoint(folder / f"{stem}.zip", steps, vn if vn.is_file() else None,
                      rb if rb.is_file() and "_replay_buffer.pkl" in needs else None, verified)
