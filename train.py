"""Train a suspension control policy: ``python train.py --config configs/train/<name>.yaml``.

A thin entry point; the logic lives in :mod:`suspension_env.agents` (also available as ``suspension-env train``).
"""

from suspension_env.agents.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
