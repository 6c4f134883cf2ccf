"""The shipped pretrained policies load by name, with their normalization, on the env they were trained on."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from suspension_env.evaluation import evaluate
from suspension_env.evaluation.policies import PRETRAINED_DIR, check_spec, pretrained_names

ROOT = Path(__file__).resolve().parents[2]


def test_unknown_pretrained_name_lists_the_shipped_ones():
    with pytest.raises(ValueError, match="no pretrained model 'nope'"):
        check_spec("pretrained:nope")


@pytest.mark.parametrize("name", pretrained_names())
def test_pretrained_policy_beats_passive_on_its_own_task(name):
    """Two held-out episodes (seeds never used in training or its periodic evaluation), whole episodes on the
    policy's own task: its mean return is above the passive car's (on quarter_course each episode is another
    course, and a linear residual need not win on every one)."""
    card = yaml.safe_load((PRETRAINED_DIR / f"{name}.yaml").read_text())
    assert (PRETRAINED_DIR / f"{name}_normalization.npz").is_file()
    ev = evaluate(card["env_id"], ["passive", f"pretrained:{name}"], episodes=2, seed=300_000,
                  env_kwargs=dict(card["env"]), progress=False)
    assert [r["policy"] for r in ev.rows] == ["passive", f"pretrained:{name}"]
    assert ev.results[f"pretrained:{name}"].returns.mean() > ev.results["passive"].returns.mean()


@pytest.mark.parametrize("name", pretrained_names())
def test_card_retrain_command_names_the_shipped_training_config(name):
    """The card's retrain command trains from a shipped config and packages the run under the same name and
    config again (a seed's model is trained by its task's config: the packaging step must say which)."""
    card = yaml.safe_load((PRETRAINED_DIR / f"{name}.yaml").read_text())
    train, package = card["retrain"].split(" && ")
    words = train.split()
    config = words[words.index("--config") + 1]
    assert (ROOT / config).is_file(), config
    stem = Path(config).stem
    assert package.split() == ["python", "-m", "suspension_env.agents.pretrained", f"runs/pretrain/{name}", name,
                               *([stem] if stem != name else [])]
