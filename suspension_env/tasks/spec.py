"""A benchmark task: an env config plus the frozen protocol it is scored on."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

#: what a policy may know beyond the present: nothing (the present observation), the road ahead (preview),
#: or its own past (memory: frame stacks, recurrent policies, the wheelbase LQR that remembers the front road)
INFORMATION_CLASSES: tuple[str, ...] = ("no_preview", "preview", "memory")


@dataclass(frozen=True)
class TaskSpec:
    """One task of the suite, frozen per version: ``<name>-v<version>``.

    ``env_config`` is a shipped env config (``suspension_env/configs/envs/<env_config>.yaml``) whose bytes hash
    to ``config_sha256``: editing the file changes the task, which then needs a new version. The held-out
    episodes are seeded ``heldout_seed, heldout_seed + 1, ..., heldout_seed + episodes - 1`` (episode ``e`` is the
    env reset with ``seed=heldout_seed + e``); no training, tuning or sweep config may draw any of them.
    ``references`` names, per information class, the classical controllers whose best scores 100 for a
    policy of that class (passive scores 0).
    """

    name: str
    version: int
    env_id: str
    env_config: str
    config_sha256: str
    episodes: int
    heldout_seed: int
    information: str
    tests: str
    references: dict[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def id(self) -> str:
        """``<name>-v<version>``."""
        return f"{self.name}-v{self.version}"

    @property
    def heldout(self) -> range:
        """The held-out episode seeds."""
        return range(self.heldout_seed, self.heldout_seed + self.episodes)

    @property
    def all_references(self) -> tuple[str, ...]:
        """Every reference of the task, of every class, each once."""
        return tuple(dict.fromkeys(n for names in self.references.values() for n in names))

    def reference_names(self, information: str) -> tuple[str, ...]:
        """The references a policy of class ``information`` is scored against: its own class's and those of
        every class that knows less (a preview policy also against the no-preview references)."""
        if information not in INFORMATION_CLASSES:
            raise ValueError(f"information must be one of {list(INFORMATION_CLASSES)}, got {information!r}")
        order = ("no_preview",) if information == "no_preview" else ("no_preview", information)
        out: list[str] = []
        for cls in order:
            out += [n for n in self.references.get(cls, ()) if n not in out]
        return tuple(out)


def file_sha256(data: bytes) -> str:
    """The SHA-256 of a config file's bytes, as hex."""
    return hashlib.sha256(data).hexdigest()
