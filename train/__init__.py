"""robustarms.train: stable-baselines3 training (``train.py``), hyperparameters keyed by env id
(``hyperparams/``), sweeps (``sweep.py``), the residual training wrapper and the train/sweep commands."""
