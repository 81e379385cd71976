"""A shipped agent's seed-0 pin, as tests/test_train.py's ``SHIPPED_SEED0`` holds it:
``python experiments/recipe_runs/pin.py ENV_ID NAME [--update tests/test_train.py]``.

The pin is the agent's nominal episode from reset seed 0 on the batched env (SCARA-v1 with the test's
``SCARA_SHORT`` kwargs, read from the test file): RMS and final error in degrees to 6 significant figures.
``--update`` rewrites that agent's entry in place (or adds it before the dict's closing brace); the test then
checks it on every run.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from pathlib import Path

DICT = "SHIPPED_SEED0 = {"
TEST_FILE = Path(__file__).resolve().parents[2] / "tests" / "test_train.py"


def test_kwargs(env_id: str, test_file: Path) -> dict:
    """The env kwargs the test measures ``env_id`` with: its ``SCARA_SHORT`` for SCARA, none for a UArm id."""
    if "SCARA" not in env_id:
        return {}
    found = re.search(r"^SCARA_SHORT = (\{.*\})$", test_file.read_text(encoding="utf-8"), re.MULTILINE)
    if not found:
        raise ValueError(f"{test_file}: no `SCARA_SHORT = {{...}}` line to take SCARA's env kwargs from")
    return ast.literal_eval(found.group(1))


def measure(env_id: str, name: str, kw: dict) -> tuple[float, float]:
    import gymnasium as gym

    import robustarms  # noqa: F401  (registers the ids)
    from robustarms.envs.batched import BatchedArmEnv
    from robustarms.eval.load_policy import load_policy
    from robustarms.eval.metrics import episode_metrics
    from robustarms.eval.rollout import rollout_batched

    policy = load_policy(name, gym.make(env_id, **kw))
    m = episode_metrics(rollout_batched(BatchedArmEnv(env_id, 1, **kw), policy, [0]))
    return float(m["rms_error_deg"][0]), float(m["final_error_deg"][0])


def entry(env_id: str, name: str, pin: tuple[float, float]) -> str:
    return f'("{env_id.split("/")[-1]}", "{name}"): ({pin[0]:.6g}, {pin[1]:.6g})'


def replace_pin(text: str, env_id: str, name: str, pin: tuple[float, float]) -> str:
    """``text`` (tests/test_train.py) with the agent's entry set to ``pin``; refuses a file with no such dict."""
    start = text.find(DICT)
    if start < 0:
        raise ValueError(f"no `{DICT}` in the file to update")
    end = text.index("\n}", start)
    key = re.escape(f'("{env_id.split("/")[-1]}", "{name}"): ')
    pattern = re.compile(key + r"\([^)]*\)")
    body = text[start:end]
    if pattern.search(body):
        body = pattern.sub(lambda _: entry(env_id, name, pin), body, count=1)
    else:
        body += f"\n    {entry(env_id, name, pin)},"
    return text[:start] + body + text[end:]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("env_id")
    p.add_argument("name")
    p.add_argument("--update", type=Path, help="rewrite the entry in this file (tests/test_train.py)")
    a = p.parse_args(argv)
    pin = measure(a.env_id, a.name, test_kwargs(a.env_id, a.update or TEST_FILE))
    print(entry(a.env_id, a.name, pin))
    if a.update:
        a.update.write_text(replace_pin(a.update.read_text(encoding="utf-8"), a.env_id, a.name, pin), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
