"""Independent random streams for the envs of a training run.

Env ``i`` of a run seeded ``s`` draws its roads, speeds and vehicle randomization (also after every autoreset)
from a generator seeded by the ``i``-th child of ``numpy.random.SeedSequence(s)`` (``SeedSequence.spawn``),
rather than ``s + i`` (SB3's and Gymnasium's convention for vector envs). With ``s + i``, runs seeded 0 and 1
share 15 of their 16 env streams, so their results are not independent samples; spawned children of
different roots do not overlap.

Each child is handed to the env as a 128-bit integer with its top bit set (Gymnasium seeds an env's
``np_random`` with ``SeedSequence(int)``). Every such seed is at least ``2**127``, so a training env never
draws the stream of an evaluation episode, which is seeded by its small episode number (``seed + e``): held-out
episodes are disjoint from every training env's stream by construction, whatever the run's seed.

Evaluation envs keep the ``seed + i`` convention: episode ``e`` of an evaluation is the single env seeded
``seed + e``, the same for every policy and every tool.
"""

from __future__ import annotations

import numpy as np

from suspension_env.validation import check_int

#: every training env's seed is at least this (the top bit of a 128-bit integer is set)
TRAINING_SEED_FLOOR = 1 << 127


def independent_seeds(seed: int, num_envs: int, stream: int = 0) -> list[int]:
    """The ``num_envs`` env seeds of a run seeded ``seed``: children of ``SeedSequence(seed)``, as integers.

    ``stream`` tells apart further groups of envs of the same run that must not share streams (an RLlib env
    runner's index, say): the children of ``SeedSequence(seed, spawn_key=(stream,))``. Stream 0 is
    ``SeedSequence(seed).spawn(num_envs)`` itself.
    """
    seed = check_int("seed", seed, minimum=0)
    num_envs = check_int("num_envs", num_envs, minimum=1)
    stream = check_int("stream", stream, minimum=0)
    root = np.random.SeedSequence(seed) if stream == 0 else np.random.SeedSequence(seed, spawn_key=(stream,))
    out = []
    for child in root.spawn(num_envs):
        words = child.generate_state(4, np.uint32).astype("<u4")
        out.append(int.from_bytes(words.tobytes(), "little") | TRAINING_SEED_FLOOR)
    return out
