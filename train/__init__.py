"""robustarms.train: stable-baselines3 training (``train.py``), hyperparameters keyed by env id
(``hyperparams/``), sweeps (``sweep.py``), the residual training wrapper and the train/sweep commands."""

# The SB3 algorithms ``robustarms train`` knows. Defined here, not in train.py, so that building the CLI's
# parser imports nothing of stable-baselines3 or torch (the core install has neither: the rl extra does).
ALGOS = ("ppo", "sac", "td3")
